//! The stacking sequence `plate.layup_deg`: ply angles in degrees, listed
//! from the top (impacted) surface `z = 0` downwards.
//!
//! Accepted forms: `"45,0,-45,90,90,-45,0,45"`, the same with `/`
//! separators and optional brackets (`"[45/0/-45/90]"`), and the
//! symmetric shorthand `"[45/0/-45/90]s"` (the plies, then their mirror
//! image). Angles are finite and within [-90, 90] degrees (a ply at
//! theta and theta + 180 is the same ply).

use crate::error::{PlateError, Result};

/// Most plies a layup may have.
pub const MAX_PLIES: usize = 256;

/// A parsed stacking sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct Layup {
    /// Ply angles (degrees), top (impacted, `z = 0`) ply first.
    pub angles_deg: Vec<f64>,
}

impl Layup {
    /// Parse a layup string; errors name the offending ply.
    pub fn parse(text: &str) -> Result<Self> {
        let err = |message: String| PlateError::Layup {
            text: text.to_string(),
            message,
        };
        let mut body = text.trim();
        let mut symmetric = false;
        if let Some(rest) = body.strip_prefix('[') {
            let Some(close) = rest.rfind(']') else {
                return Err(err("'[' without a closing ']'".into()));
            };
            let suffix = rest[close + 1..].trim();
            match suffix {
                "" => {}
                "s" | "S" => symmetric = true,
                other => {
                    return Err(err(format!(
                        "unknown suffix '{other}' after ']' (allowed: nothing or 's' for symmetric)"
                    )))
                }
            }
            body = rest[..close].trim();
        } else if body.contains(']') {
            return Err(err("']' without an opening '['".into()));
        }
        if body.is_empty() {
            return Err(err(
                "no plies (expected comma-separated angles in degrees, e.g. \"0,90,90,0\")".into(),
            ));
        }
        let mut angles = Vec::new();
        for (i, tok) in body.split([',', '/']).enumerate() {
            let tok = tok.trim();
            if tok.is_empty() {
                return Err(err(format!("ply {} is empty", i + 1)));
            }
            let a: f64 = tok.parse().map_err(|_| {
                err(format!(
                    "ply {}: '{tok}' is not a number (angles in degrees, e.g. -45)",
                    i + 1
                ))
            })?;
            if !(a.is_finite() && (-90.0..=90.0).contains(&a)) {
                return Err(err(format!(
                    "ply {}: {tok} deg outside [-90, 90] deg",
                    i + 1
                )));
            }
            angles.push(a);
        }
        if symmetric {
            let mirror: Vec<f64> = angles.iter().rev().copied().collect();
            angles.extend(mirror);
        }
        if angles.len() > MAX_PLIES {
            return Err(err(format!(
                "{} plies, at most {MAX_PLIES} allowed",
                angles.len()
            )));
        }
        Ok(Layup { angles_deg: angles })
    }

    /// Number of plies.
    pub fn len(&self) -> usize {
        self.angles_deg.len()
    }

    /// Never true for a parsed layup.
    pub fn is_empty(&self) -> bool {
        self.angles_deg.is_empty()
    }

    /// The layup as a canonical comma-separated string.
    pub fn to_text(&self) -> String {
        self.angles_deg
            .iter()
            .map(|a| format!("{a}"))
            .collect::<Vec<_>>()
            .join(",")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_forms() {
        let q = Layup::parse("45,0,-45,90,90,-45,0,45").unwrap();
        assert_eq!(
            q.angles_deg,
            vec![45.0, 0.0, -45.0, 90.0, 90.0, -45.0, 0.0, 45.0]
        );
        assert_eq!(Layup::parse("[45/0/-45/90]s").unwrap(), q);
        assert_eq!(Layup::parse(" [ 45 / 0 / -45 / 90 ] S ").unwrap(), q);
        assert_eq!(Layup::parse("0").unwrap().angles_deg, vec![0.0]);
        assert_eq!(Layup::parse("[0, 90]").unwrap().angles_deg, vec![0.0, 90.0]);
        assert_eq!(Layup::parse("22.5,-67.5").unwrap().to_text(), "22.5,-67.5");
    }

    #[test]
    fn errors_name_the_ply() {
        let cases = [
            ("", "no plies"),
            ("[]s", "no plies"),
            ("0,,90", "ply 2 is empty"),
            ("0,ninety", "ply 2: 'ninety' is not a number"),
            ("0,95", "ply 2: 95 deg outside [-90, 90]"),
            ("0,NaN", "ply 2"),
            ("[0/90", "without a closing"),
            ("0/90]", "without an opening"),
            ("[0/90]t", "unknown suffix 't'"),
        ];
        for (text, want) in cases {
            let e = Layup::parse(text).unwrap_err().to_string();
            assert!(e.contains(want), "{text:?}: {e}");
            assert!(e.contains("plate.layup_deg"), "{e}");
        }
        let long = vec!["0"; MAX_PLIES + 1].join(",");
        assert!(Layup::parse(&long)
            .unwrap_err()
            .to_string()
            .contains("at most"));
    }
}
