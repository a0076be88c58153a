//! Algorithm tests with in-process mock slaves.

use super::*;
use fmi_export::{Causality, VarType};

fn var(name: &str, causality: Causality) -> VarInfo {
    VarInfo {
        name: name.into(),
        ty: VarType::Real,
        len: 1,
        causality,
        unit: None,
    }
}

/// Mass on a spring to the wall, coupled by a spring to another mass whose
/// position is the input `x_other` (held over the step; RK4 sub-steps).
struct Oscillator {
    name: String,
    vars: Vec<VarInfo>,
    x: f64,
    v: f64,
    x_other: f64,
    saved: Vec<(f64, f64)>,
}

impl Oscillator {
    fn new(name: &str, x0: f64) -> Self {
        Oscillator {
            name: name.into(),
            vars: vec![
                var("x", Causality::Output),
                var("x_other", Causality::Input),
            ],
            x: x0,
            v: 0.0,
            x_other: 0.0,
            saved: Vec::new(),
        }
    }
}

impl Slave for Oscillator {
    fn name(&self) -> &str {
        &self.name
    }
    fn variables(&self) -> &[VarInfo] {
        &self.vars
    }
    fn enter_initialization(&mut self, _: f64, _: Option<f64>) -> Result<()> {
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<()> {
        Ok(())
    }
    fn get(&mut self, var: usize, out: &mut Values) -> Result<()> {
        if let Values::Real(b) = out {
            b[0] = if var == 0 { self.x } else { self.x_other };
        }
        Ok(())
    }
    fn set(&mut self, var: usize, vals: &Values) -> Result<()> {
        if let (1, Values::Real(b)) = (var, vals) {
            self.x_other = b[0];
        }
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64) -> Result<()> {
        let n = 20;
        let dt = h / n as f64;
        let xo = self.x_other;
        let acc = |x: f64| -x - (x - xo);
        for _ in 0..n {
            let (x, v) = (self.x, self.v);
            let (k1x, k1v) = (v, acc(x));
            let (k2x, k2v) = (v + 0.5 * dt * k1v, acc(x + 0.5 * dt * k1x));
            let (k3x, k3v) = (v + 0.5 * dt * k2v, acc(x + 0.5 * dt * k2x));
            let (k4x, k4v) = (v + dt * k3v, acc(x + dt * k3x));
            self.x += dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            self.v += dt / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        }
        Ok(())
    }
    fn terminate(&mut self) -> Result<()> {
        Ok(())
    }
    fn save_state(&mut self) -> Result<usize> {
        self.saved.push((self.x, self.v));
        Ok(self.saved.len() - 1)
    }
    fn restore_state(&mut self, s: usize) -> Result<()> {
        (self.x, self.v) = self.saved[s];
        Ok(())
    }
}

fn oscillators(alg: Box<dyn Algorithm>, h: f64) -> Execution {
    let mut ex = Execution::new(Clock::new(h).unwrap(), alg);
    ex.add_slave(Box::new(Oscillator::new("a", 1.0)), 1)
        .unwrap();
    ex.add_slave(Box::new(Oscillator::new("b", 0.0)), 1)
        .unwrap();
    ex.connect(("a", "x"), ("b", "x_other")).unwrap();
    ex.connect(("b", "x"), ("a", "x_other")).unwrap();
    ex
}

fn max_error(mut ex: Execution, t_end: f64) -> f64 {
    ex.initialize(0, Some(t_end)).unwrap();
    let xa = ex.var_ref("a", "x").unwrap();
    let xb = ex.var_ref("b", "x").unwrap();
    let n = ex.clock().ticks_for(t_end).unwrap();
    let s3 = 3f64.sqrt();
    let mut err: f64 = 0.0;
    for _ in 0..n {
        ex.step().unwrap();
        let t = ex.time();
        let ea = 0.5 * (t.cos() + (s3 * t).cos());
        let eb = 0.5 * (t.cos() - (s3 * t).cos());
        err = err
            .max((ex.value(xa).scalar() - ea).abs())
            .max((ex.value(xb).scalar() - eb).abs());
    }
    err
}

#[test]
fn coupled_oscillators_converge_jacobi_and_gauss_seidel() {
    for (name, mk) in [
        (
            "jacobi",
            (|| Box::new(FixedStepJacobi) as Box<dyn Algorithm>) as fn() -> Box<dyn Algorithm>,
        ),
        ("gauss-seidel", || Box::new(FixedStepGaussSeidel::default())),
    ] {
        let e1 = max_error(oscillators(mk(), 1e-2), 5.0);
        let e2 = max_error(oscillators(mk(), 5e-3), 5.0);
        assert!(e1 < 2e-2, "{name}: error {e1}");
        // First-order convergence in the communication step.
        let ratio = e1 / e2;
        assert!(
            ratio > 1.7 && ratio < 2.3,
            "{name}: ratio {ratio} ({e1} / {e2})"
        );
    }
}

#[test]
fn save_and_restore_reproduce_the_trajectory() {
    let mut ex = oscillators(Box::new(FixedStepGaussSeidel::default()), 1e-2);
    ex.initialize(0, None).unwrap();
    for _ in 0..50 {
        ex.step().unwrap();
    }
    let saved = ex.save_state().unwrap();
    for _ in 0..50 {
        ex.step().unwrap();
    }
    let xa = ex.var_ref("a", "x").unwrap();
    let first = ex.value(xa).scalar();
    ex.restore_state(&saved).unwrap();
    assert_eq!(ex.ticks(), 50);
    for _ in 0..50 {
        ex.step().unwrap();
    }
    assert_eq!(ex.value(xa).scalar().to_bits(), first.to_bits());
}

/// Records its steps and the input it saw; outputs its step count.
struct Recorder {
    name: String,
    vars: Vec<VarInfo>,
    steps: std::rc::Rc<std::cell::RefCell<Vec<(f64, f64, f64)>>>,
    input: f64,
    count: f64,
    blow_up_at: Option<usize>,
}

impl Slave for Recorder {
    fn name(&self) -> &str {
        &self.name
    }
    fn variables(&self) -> &[VarInfo] {
        &self.vars
    }
    fn enter_initialization(&mut self, _: f64, _: Option<f64>) -> Result<()> {
        Ok(())
    }
    fn exit_initialization(&mut self) -> Result<()> {
        Ok(())
    }
    fn get(&mut self, _: usize, out: &mut Values) -> Result<()> {
        if let Values::Real(b) = out {
            b[0] = self.count;
        }
        Ok(())
    }
    fn set(&mut self, _: usize, vals: &Values) -> Result<()> {
        self.input = vals.scalar();
        Ok(())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        self.steps.borrow_mut().push((t, h, self.input));
        self.count += 1.0;
        if Some(self.steps.borrow().len()) == self.blow_up_at {
            self.count = f64::NAN;
        }
        Ok(())
    }
    fn terminate(&mut self) -> Result<()> {
        Ok(())
    }
    fn save_state(&mut self) -> Result<usize> {
        Ok(0)
    }
    fn restore_state(&mut self, _: usize) -> Result<()> {
        Ok(())
    }
}

type Log = std::rc::Rc<std::cell::RefCell<Vec<(f64, f64, f64)>>>;

fn recorder(name: &str) -> (Box<Recorder>, Log) {
    let log: Log = Default::default();
    (
        Box::new(Recorder {
            name: name.into(),
            vars: vec![var("count", Causality::Output), var("in", Causality::Input)],
            steps: log.clone(),
            input: -1.0,
            count: 0.0,
            blow_up_at: None,
        }),
        log,
    )
}

#[test]
fn step_multiples_schedule_and_hold() {
    for gs in [false, true] {
        let alg: Box<dyn Algorithm> = if gs {
            Box::new(FixedStepGaussSeidel::new(vec![0, 1]))
        } else {
            Box::new(FixedStepJacobi)
        };
        let mut ex = Execution::new(Clock::new(0.5).unwrap(), alg);
        let (fast, flog) = recorder("fast");
        let (slow, slog) = recorder("slow");
        ex.add_slave(fast, 1).unwrap();
        ex.add_slave(slow, 3).unwrap();
        ex.connect(("slow", "count"), ("fast", "in")).unwrap();
        ex.connect(("fast", "count"), ("slow", "in")).unwrap();
        ex.initialize(0, None).unwrap();
        for _ in 0..9 {
            ex.step().unwrap();
        }
        let f = flog.borrow();
        let s = slog.borrow();
        assert_eq!(f.len(), 9);
        assert_eq!(
            s.iter().map(|x| (x.0, x.1)).collect::<Vec<_>>(),
            vec![(0.0, 1.5), (1.5, 1.5), (3.0, 1.5)]
        );
        // The fast slave sees the slow one's output held between its steps.
        let seen: Vec<f64> = f.iter().map(|x| x.2).collect();
        assert_eq!(
            seen,
            vec![0.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 3.0, 3.0],
            "gs={gs}"
        );
        // The slow slave gets the impulse-average of the fast one's outputs
        // since its last step. In Gauss–Seidel order [fast, slow] fast has
        // already stepped; in Jacobi the first window has no samples yet.
        let seen: Vec<f64> = s.iter().map(|x| x.2).collect();
        if gs {
            assert!((seen[0] - 1.0 / 3.0).abs() < 1e-15, "{seen:?}");
            assert_eq!(&seen[1..], &[3.0, 6.0]);
        } else {
            assert_eq!(seen, vec![0.0, 2.0, 5.0]);
        }
        for (k, x) in f.iter().enumerate() {
            assert_eq!(x.0, k as f64 * 0.5);
        }
    }
}

#[test]
fn initialisation_propagates_backward_connections_only() {
    // Order [a, b]: b -> a is backward (propagated in init), a -> b forward.
    let mut ex = Execution::new(
        Clock::new(1.0).unwrap(),
        Box::new(FixedStepGaussSeidel::new(vec![0, 1])),
    );
    let (a, alog) = recorder("a");
    let (b, blog) = recorder("b");
    ex.add_slave(a, 1).unwrap();
    ex.add_slave(b, 1).unwrap();
    ex.connect(("b", "count"), ("a", "in")).unwrap();
    ex.connect(("a", "count"), ("b", "in")).unwrap();
    ex.initialize(0, None).unwrap();
    let r = ex.var_ref("a", "in").unwrap();
    assert_eq!(ex.value(r).scalar(), 0.0); // set from b's count in init
    let r = ex.var_ref("b", "in").unwrap();
    assert_eq!(ex.value(r).scalar(), 0.0); // untouched buffer
    ex.step().unwrap();
    assert_eq!(alog.borrow()[0].2, 0.0);
    assert_eq!(blog.borrow()[0].2, 1.0);
}

#[test]
fn non_finite_output_fails_with_time_unit_and_quantity() {
    let mut ex = Execution::new(Clock::new(0.25).unwrap(), Box::new(FixedStepJacobi));
    let (mut a, _) = recorder("bar");
    a.blow_up_at = Some(3);
    ex.add_slave(a, 2).unwrap();
    let r = ex.var_ref("bar", "count").unwrap();
    ex.watch(r);
    ex.initialize(0, None).unwrap();
    let mut err = None;
    for _ in 0..10 {
        if let Err(e) = ex.step() {
            err = Some(e);
            break;
        }
    }
    let e = err.expect("must fail");
    let msg = e.to_string();
    assert!(matches!(e, Error::RunFailed { .. }));
    assert!(msg.contains("t = 1.5"), "{msg}");
    assert!(msg.contains("in bar"), "{msg}");
    assert!(msg.contains("count became NaN"), "{msg}");
}

#[test]
fn connection_errors() {
    let mut ex = Execution::new(Clock::new(1.0).unwrap(), Box::new(FixedStepJacobi));
    let (a, _) = recorder("a");
    let (b, _) = recorder("b");
    ex.add_slave(a, 1).unwrap();
    ex.add_slave(b, 1).unwrap();
    let e = ex
        .connect(("a", "in"), ("b", "in"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("is not an output"), "{e}");
    let e = ex
        .connect(("a", "count"), ("b", "count"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("is not an input"), "{e}");
    let e = ex
        .connect(("a", "nope"), ("b", "in"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("no variable \"nope\""), "{e}");
    let e = ex
        .connect(("c", "count"), ("b", "in"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown component \"c\""), "{e}");
    ex.connect(("a", "count"), ("b", "in")).unwrap();
    let e = ex
        .connect(("a", "count"), ("b", "in"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("already connected"), "{e}");
    let (c, _) = recorder("a");
    assert!(ex.add_slave(c, 1).is_err());
}

#[test]
fn integer_ticks_do_not_drift() {
    let h = 1e-7;
    let clock = Clock::new(h).unwrap();
    let n = clock.ticks_for(0.1).unwrap();
    assert_eq!(n, 1_000_000);
    let mut acc = 0.0f64;
    for _ in 0..n {
        acc += h;
    }
    // Accumulating drifts; the integer clock does not.
    assert!(
        (acc - 0.1).abs() > 1e-12,
        "accumulation drift expected: {acc}"
    );
    assert_eq!(clock.time(n), 0.1);
    assert_eq!(clock.time(250_000), 0.025);
    // Run an execution 10^6 steps and check the final time.
    let mut ex = Execution::new(Clock::new(h).unwrap(), Box::new(FixedStepJacobi));
    let (a, log) = recorder("a");
    ex.add_slave(a, 4).unwrap();
    ex.initialize(0, None).unwrap();
    for _ in 0..n {
        ex.step().unwrap();
    }
    assert_eq!(ex.time(), 0.1);
    let l = log.borrow();
    assert_eq!(l.len(), 250_000);
    assert_eq!(l.last().unwrap().0, clock.time(n - 4));
    assert!(clock.ticks_for(0.10000005).is_err());
    assert!(Clock::new(1.5e-13).is_err());
    assert!(Clock::new(0.0).is_err());
}

#[test]
fn multi_rate_transfer_conserves_impulse() {
    for gs in [false, true] {
        let alg: Box<dyn Algorithm> = if gs {
            Box::new(FixedStepGaussSeidel::new(vec![0, 1]))
        } else {
            Box::new(FixedStepJacobi)
        };
        let h = 0.5;
        let mut ex = Execution::new(Clock::new(h).unwrap(), alg);
        let (fast, _) = recorder("fast");
        let (slow, slog) = recorder("slow");
        ex.add_slave(fast, 1).unwrap();
        ex.add_slave(slow, 3).unwrap();
        // fast's count after step k is k + 1: the "force" of step k.
        ex.connect(("fast", "count"), ("slow", "in")).unwrap();
        ex.initialize(0, None).unwrap();
        let n = 30;
        for _ in 0..n {
            ex.step().unwrap();
        }
        let s = slog.borrow();
        let applied: f64 = s.iter().map(|x| x.2 * x.1).sum();
        // Impulse produced by fast over the steps that slow has consumed.
        let consumed_steps = if gs { n - 2 } else { n - 3 };
        let produced: f64 = (1..=consumed_steps).map(|k| k as f64 * h).sum();
        assert!(
            (applied - produced).abs() < 1e-9,
            "gs={gs}: applied {applied}, produced {produced}"
        );
    }
    // Equal multiples: values pass through unchanged.
    let mut ex = Execution::new(Clock::new(0.1).unwrap(), Box::new(FixedStepJacobi));
    let (a, _) = recorder("a");
    let (b, blog) = recorder("b");
    ex.add_slave(a, 2).unwrap();
    ex.add_slave(b, 2).unwrap();
    ex.connect(("a", "count"), ("b", "in")).unwrap();
    ex.initialize(0, None).unwrap();
    for _ in 0..6 {
        ex.step().unwrap();
    }
    assert_eq!(
        blog.borrow().iter().map(|x| x.2).collect::<Vec<_>>(),
        vec![0.0, 1.0, 2.0]
    );
}

/// The CSV writer and reader (the `csv` crate): the bytes of a row are
/// the `{:e}` numbers joined by commas, the byte count at a mark is the
/// file's length, a resumed file continues exactly there, and every value
/// reads back bit for bit.
#[test]
fn csv_sink_rows_marks_and_read_back() {
    use crate::cosim::observers::{CsvMark, CsvSink};
    let dir = std::env::temp_dir().join(format!("hail-csv-sink-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (path, tmp) = (dir.join("x.csv"), dir.join("x.csv.tmp"));
    let vals = [0.1 + 0.2, -1.5e-300, 6.02214076e23, 0.0, -0.0];
    let mut w = CsvSink::create(&tmp, ["time_s", "a", "b", "c", "d", "e"]).unwrap();
    w.row(0.0, vals).unwrap();
    let bytes = w.flush().unwrap();
    let expected = "time_s,a,b,c,d,e\n0e0,3.0000000000000004e-1,-1.5e-300,6.02214076e23,0e0,-0e0\n";
    assert_eq!(std::fs::read_to_string(&tmp).unwrap(), expected);
    assert_eq!(bytes, expected.len() as u64);
    w.row(1e-7, vals).unwrap();
    w.flush().unwrap();
    drop(w);
    // Resume at the mark after the first row: the second row is cut off.
    let mark = CsvMark { bytes, rows: 1 };
    let mut w = CsvSink::append(&path, &tmp, mark).unwrap();
    w.row(2e-7, [1.0; 5]).unwrap();
    let total = w.flush().unwrap();
    let text = std::fs::read_to_string(&tmp).unwrap();
    assert_eq!(text.len() as u64, total);
    assert!(text.ends_with("\n2e-7,1e0,1e0,1e0,1e0,1e0\n"), "{text}");
    assert_eq!(text.lines().count(), 3);
    let csv = crate::figures::Csv::parse(&text);
    assert_eq!(csv.headers, ["time_s", "a", "b", "c", "d", "e"]);
    for (x, y) in csv.rows[0][1..].iter().zip(vals) {
        assert_eq!(x.to_bits(), y.to_bits());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The reader takes quoted fields, surrounding spaces and blank lines.
#[test]
fn csv_reader_quotes_spaces_blank_lines() {
    let c = crate::figures::Csv::parse(
        "\"time_s\",\"force, N\"\n\n1e-6, 2.5\n  \n2e-6,\"3\"\n3e-6,oops\n",
    );
    assert_eq!(c.headers, ["time_s", "force, N"]);
    assert_eq!(c.rows.len(), 3);
    assert_eq!(c.column("force, N").unwrap()[..2], [2.5, 3.0]);
    assert!(c.column("force, N").unwrap()[2].is_nan());
}
