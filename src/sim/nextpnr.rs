//! nextpnr's `--report` JSON: Fmax per clock, utilisation, critical paths; and
//! the verdict of a run against the clocks it must reach.

use crate::error::{Error, Result};
use serde_json::Value;

/// One clock domain after routing.
#[derive(Clone, Debug, PartialEq)]
pub struct ClockResult {
    /// As nextpnr names the clock's global net, tidied (`clock`, `pll.clkop`).
    pub name: String,
    /// Fmax nextpnr achieved (MHz).
    pub achieved: f64,
    /// What the LPF (or a PLL's derived constraint) asked for (MHz).
    pub constraint: f64,
    /// The worst path's endpoints within the domain, `from → to` (cell.port).
    pub path: Option<(String, String)>,
}

impl ClockResult {
    /// Slack in ns against `mhz`: `1/mhz − 1/achieved`.
    pub fn slack_ns(&self, mhz: f64) -> f64 {
        1000.0 / mhz - 1000.0 / self.achieved
    }
}

/// What one placement and routing reported.
#[derive(Clone, Debug, PartialEq)]
pub struct PnrReport {
    pub clocks: Vec<ClockResult>,
    /// `(resource, used, available)`, nextpnr's names (`TRELLIS_COMB`, `DP16KD`, …).
    pub utilisation: Vec<(String, u64, u64)>,
}

/// `$glbnet$clock$TRELLIS_IO_IN` → `clock`.
pub fn tidy_clock(name: &str) -> String {
    let n = name.strip_prefix("$glbnet$").unwrap_or(name);
    let n = n.strip_suffix("$TRELLIS_IO_IN").unwrap_or(n);
    n.to_string()
}

fn endpoint(v: &Value) -> String {
    let cell = v["cell"].as_str().unwrap_or("?");
    match v["port"].as_str() {
        Some(p) => format!("{cell}.{p}"),
        None => cell.to_string(),
    }
}

impl PnrReport {
    /// Parses the text of `report.json`.
    pub fn parse(text: &str) -> Result<PnrReport> {
        let bad = |what: &str| Error::Tool(format!("nextpnr report: {what}"));
        let v: Value = serde_json::from_str(text).map_err(|e| bad(&e.to_string()))?;
        let fmax = v["fmax"].as_object().ok_or_else(|| bad("no fmax"))?;
        let mut clocks = vec![];
        for (name, f) in fmax {
            let achieved = f["achieved"]
                .as_f64()
                .ok_or_else(|| bad("fmax without achieved"))?;
            let constraint = f["constraint"]
                .as_f64()
                .ok_or_else(|| bad("fmax without constraint"))?;
            // The domain's own worst path: from its posedge to its posedge.
            let edge = format!("posedge {name}");
            let path = v["critical_paths"].as_array().and_then(|ps| {
                ps.iter()
                    .find(|p| p["from"] == edge.as_str() && p["to"] == edge.as_str())
                    .and_then(|p| {
                        let steps = p["path"].as_array()?;
                        Some((
                            endpoint(&steps.first()?["from"]),
                            endpoint(&steps.last()?["to"]),
                        ))
                    })
            });
            clocks.push(ClockResult {
                name: tidy_clock(name),
                achieved,
                constraint,
                path,
            });
        }
        let mut utilisation = vec![];
        if let Some(u) = v["utilization"].as_object() {
            for (k, e) in u {
                let (used, avail) = (e["used"].as_u64(), e["available"].as_u64());
                if let (Some(a), Some(b)) = (used, avail) {
                    utilisation.push((k.clone(), a, b));
                }
            }
        }
        Ok(PnrReport {
            clocks,
            utilisation,
        })
    }

    /// Used count of a resource (0 when absent).
    pub fn used(&self, resource: &str) -> u64 {
        self.utilisation
            .iter()
            .find(|(k, _, _)| k == resource)
            .map_or(0, |u| u.1)
    }
}

/// A clock's requirement: at least `mhz` (the LPF's constraint, or more when
/// the build asks for a margin above it). `clock` matches the tidied name by
/// substring.
#[derive(Clone, Debug, PartialEq)]
pub struct Requirement {
    pub clock: String,
    pub mhz: f64,
}

/// What a clock must reach: the largest matching requirement, at least its
/// constraint.
pub fn required(c: &ClockResult, reqs: &[Requirement]) -> f64 {
    reqs.iter()
        .filter(|r| c.name.contains(&r.clock))
        .map(|r| r.mhz)
        .fold(c.constraint, f64::max)
}

/// The worst clock of all seeds, by margin against its requirement: `Ok` if
/// every clock of every seed reaches it, else the one-line error naming the
/// clock, the seed, achieved and required MHz and the critical path.
pub fn verdict(design: &str, runs: &[(u32, PnrReport)], reqs: &[Requirement]) -> Result<()> {
    let mut worst: Option<(f64, u32, &ClockResult, f64)> = None;
    for (seed, r) in runs {
        for c in &r.clocks {
            let need = required(c, reqs);
            let ratio = c.achieved / need;
            if worst.as_ref().is_none_or(|w| ratio < w.0) {
                worst = Some((ratio, *seed, c, need));
            }
        }
    }
    match worst {
        Some((ratio, seed, c, need)) if ratio < 1.0 => Err(Error::Tool(format!(
            "{design} misses timing: clock {} reaches {:.2} MHz at seed {seed}, {:.2} MHz required (slack {:.2} ns); critical path {}",
            c.name,
            c.achieved,
            need,
            -c.slack_ns(need).abs(),
            c.path
                .as_ref()
                .map_or("(not reported)".to_string(), |(a, b)| format!("{a} -> {b}"))
        ))),
        None => Err(Error::Tool(format!(
            "{design}: nextpnr reported no clock (is the clock port constrained in the LPF?)"
        ))),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shape of a real report (nextpnr-ecp5 0.11, the paper core, seed 3).
    const REPORT: &str = r#"{"critical_paths":[
      {"from":"posedge $glbnet$clock$TRELLIS_IO_IN","to":"posedge $glbnet$clock$TRELLIS_IO_IN",
       "path":[{"delay":5.83,"from":{"cell":"chan__0.v.banks__0.mem.0.0","loc":[60,70],"port":"DOB4"},
                "to":{"cell":"chan__0.v.banks__0.mem.0.0","loc":[60,70],"port":"DOB4"},"type":"clk-to-q"},
               {"delay":0.25,"from":{"cell":"x","port":"ADA8"},"to":{"cell":"chan__0.v.tree.x__0_DP16KD_DOA9","port":"ADA8"},"type":"setup"}]},
      {"from":"<async>","to":"posedge $glbnet$clock$TRELLIS_IO_IN","path":[]}],
     "fmax":{"$glbnet$clock$TRELLIS_IO_IN":{"achieved":75.15,"constraint":82.0}},
     "utilization":{"DP16KD":{"available":208,"used":75},"TRELLIS_COMB":{"available":83640,"used":5765}}}"#;

    #[test]
    fn parses_fmax_path_and_utilisation() {
        let r = PnrReport::parse(REPORT).unwrap();
        assert_eq!(r.clocks.len(), 1);
        let c = &r.clocks[0];
        assert_eq!(c.name, "clock");
        assert_eq!((c.achieved, c.constraint), (75.15, 82.0));
        let (a, b) = c.path.clone().unwrap();
        assert_eq!(a, "chan__0.v.banks__0.mem.0.0.DOB4");
        assert_eq!(b, "chan__0.v.tree.x__0_DP16KD_DOA9.ADA8");
        assert_eq!(r.used("DP16KD"), 75);
        assert_eq!(r.used("MULT18X18D"), 0);
        // 1/82 − 1/75.15 µs = −1.111 ns
        assert!(
            (c.slack_ns(82.0) + 1.1115).abs() < 1e-3,
            "{}",
            c.slack_ns(82.0)
        );
    }

    #[test]
    fn a_miss_names_clock_seed_numbers_and_path() {
        let r = PnrReport::parse(REPORT).unwrap();
        let e = verdict("refocus_core", &[(2, r.clone())], &[]).unwrap_err();
        let s = e.to_string();
        for want in [
            "clock clock",
            "75.15 MHz",
            "seed 2",
            "82.00 MHz required",
            "DOB4 -> ",
            "ADA8",
        ] {
            assert!(s.contains(want), "{want}: {s}");
        }
        assert_eq!(e.exit_code(), 1);
        // met when the requirement is below the achieved rate and the constraint is
        let mut ok = r.clone();
        ok.clocks[0].constraint = 74.25;
        assert!(verdict("x", &[(1, ok.clone())], &[]).is_ok());
        // a stated requirement above the constraint rules
        let need = [Requirement {
            clock: "clock".into(),
            mhz: 81.675,
        }];
        assert!(verdict("x", &[(1, ok)], &need).is_err());
        assert!(verdict("x", &[], &[]).is_err());
    }
}
