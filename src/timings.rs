//! Wall-time of named pipeline stages, reported by every command's `--timings` flag as one
//! JSON object line (`{"load":0.012,"solve":0.004}`), in the order the stages ran.

use std::time::Instant;

/// Named stage durations in seconds, in the order they were recorded.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Timings {
    stages: Vec<(String, f64)>,
}

impl Timings {
    /// An empty record.
    pub fn new() -> Timings {
        Timings::default()
    }

    /// Runs `f`, adds its wall time under `stage` (accumulating if the stage exists), and
    /// returns its result.
    pub fn time<T>(&mut self, stage: &str, f: impl FnOnce() -> T) -> T {
        let start = Instant::now();
        let out = f();
        self.add(stage, start.elapsed().as_secs_f64());
        out
    }

    /// Adds `seconds` to `stage`, creating it at the end if new.
    pub fn add(&mut self, stage: &str, seconds: f64) {
        match self.stages.iter_mut().find(|(s, _)| s == stage) {
            Some((_, t)) => *t += seconds,
            None => self.stages.push((stage.to_string(), seconds)),
        }
    }

    /// The recorded stages and their seconds, in order.
    pub fn stages(&self) -> &[(String, f64)] {
        &self.stages
    }

    /// One-line JSON object mapping stage names to seconds, in recording order.
    pub fn to_json(&self) -> String {
        let fields: Vec<String> = self
            .stages
            .iter()
            .map(|(s, t)| format!("{}:{}", serde_json::Value::from(s.as_str()), t))
            .collect();
        format!("{{{}}}", fields.join(","))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_keeps_order_and_accumulates() {
        let mut t = Timings::new();
        t.add("load", 0.5);
        t.add("solve", 0.25);
        t.add("load", 0.25);
        assert_eq!(t.to_json(), r#"{"load":0.75,"solve":0.25}"#);
        let v: serde_json::Value = serde_json::from_str(&t.to_json()).expect("valid JSON");
        assert_eq!(v["solve"], 0.25);
        assert_eq!(t.time("x", || 7), 7);
        assert_eq!(t.stages().len(), 3);
    }
}
