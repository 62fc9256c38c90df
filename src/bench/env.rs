//! The benches' settings from environment variables (`GEARSWEEP_…`): one value with a default,
//! a comma-separated list, and grid sizes held to `tehl.point.nodes`' own rule. A value that
//! does not parse is an error naming the variable, never a silent default.

use crate::config::TehlConfig;
use anyhow::{anyhow, bail};

/// Variable `name` parsed as T, or `default` when it is not set.
pub fn value<T: std::str::FromStr>(name: &str, default: T) -> anyhow::Result<T> {
    parse_value(name, std::env::var(name).ok(), default)
}

/// The comma-separated numbers of variable `name`, each finite and ≥ 1, when it is set.
pub fn list(name: &str) -> anyhow::Result<Option<Vec<f64>>> {
    parse_list(name, std::env::var(name).ok())
}

/// The point-contact grids of variable `name` (comma-separated node counts), or `default`;
/// each held to the rule `tehl.point.nodes` is (2^k + 1 in the solver's range).
pub fn point_grids(name: &str, default: &[usize]) -> anyhow::Result<Vec<usize>> {
    parse_grids(name, std::env::var(name).ok(), default)
}

fn parse_value<T: std::str::FromStr>(
    name: &str,
    set: Option<String>,
    default: T,
) -> anyhow::Result<T> {
    match set {
        Some(v) => v
            .trim()
            .parse()
            .map_err(|_| anyhow!("{name}={v:?} is not a valid value")),
        None => Ok(default),
    }
}

fn parse_list(name: &str, set: Option<String>) -> anyhow::Result<Option<Vec<f64>>> {
    let Some(v) = set else {
        return Ok(None);
    };
    let parsed: Result<Vec<f64>, _> = v.split(',').map(|s| s.trim().parse::<f64>()).collect();
    match parsed {
        Ok(p) if !p.is_empty() && p.iter().all(|x| x.is_finite() && *x >= 1.0) => Ok(Some(p)),
        _ => bail!("{name}={v:?}: a comma-separated list of numbers >= 1"),
    }
}

fn parse_grids(name: &str, set: Option<String>, default: &[usize]) -> anyhow::Result<Vec<usize>> {
    let grids = match parse_list(name, set)? {
        Some(v) if v.iter().any(|n| n.fract() != 0.0) => {
            bail!("{name}: node counts are whole numbers")
        }
        Some(v) => v.into_iter().map(|n| n as usize).collect(),
        None => default.to_vec(),
    };
    for &nodes in &grids {
        let mut cfg = TehlConfig::default();
        cfg.point.nodes = nodes;
        if let Err(inv) = cfg.validate() {
            bail!("{name}: {}", inv.message);
        }
    }
    Ok(grids)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set(v: &str) -> Option<String> {
        Some(v.to_string())
    }

    #[test]
    fn settings_parse_or_name_their_variable() {
        assert_eq!(parse_value("V", set(" 17 "), 3usize).unwrap(), 17);
        assert_eq!(parse_value("V", None, 3usize).unwrap(), 3);
        let e = parse_value("GEARSWEEP_X", set("x"), 3usize).unwrap_err();
        assert!(e.to_string().contains("GEARSWEEP_X"), "{e}");
        assert_eq!(
            parse_grids("N", set("65, 129"), &[257]).unwrap(),
            vec![65, 129]
        );
        assert_eq!(parse_grids("N", None, &[257]).unwrap(), vec![257]);
        for bad in ["100", "65.5", "0", "", "65,x"] {
            let e = parse_grids("GEARSWEEP_N", set(bad), &[257]).unwrap_err();
            assert!(e.to_string().contains("GEARSWEEP_N"), "{bad:?}: {e}");
        }
        assert!(parse_list("L", set("1,4,8")).unwrap().is_some());
        assert!(parse_list("L", set("0.5")).is_err());
    }
}
