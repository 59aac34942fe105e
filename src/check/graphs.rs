//! The behavior graph and the sensor graph have no cycles; `priority(B)` names a behavior with a
//! priority ruleset.

use super::*;
use crate::graph::cycles;

impl Checker<'_> {
    /// `priority(B)` needs B to have a priority ruleset.
    pub(super) fn priority_sensors(&mut self) {
        for (sensor, b) in std::mem::take(&mut self.priority_reads) {
            if !self.has_priority[b.0 as usize] {
                let beh = self.model.behavior(b);
                let d = Diagnostic::error(
                    CheckCode::NoPriority,
                    format!("behavior `{}` has no priority ruleset", beh.name),
                    self.model.var(sensor).span,
                    format!("reads `priority({})`", beh.name),
                )
                .with_label(beh.span, "declared here")
                .with_help("add `priority { if … then priority is HIGH; }` to the behavior");
                self.diags.push(d);
            }
            self.priority_reads.push((sensor, b));
        }
    }

    // ------------------------------------------------------------------ graphs

    /// Reports the cycles through `children` (each at the edge that closes it: [`crate::graph::cycles`]).
    pub(super) fn behavior_cycles(&mut self) {
        let edges: Vec<Vec<usize>> = self
            .model
            .behaviors
            .iter()
            .map(|b| b.children().iter().map(|c| c.0 as usize).collect())
            .collect();
        for cycle in cycles(&edges) {
            let path: Vec<&str> = cycle.path().map(|b| self.model.behaviors[b].name.as_str()).collect();
            let span = self
                .child_spans
                .get(&BehaviorId(cycle.from as u32))
                .and_then(|s| s.get(cycle.index))
                .copied();
            let span = span.unwrap_or(self.model.behaviors[cycle.from].span);
            let d = Diagnostic::error(
                CheckCode::HierarchyCycle,
                format!("behavior cycle: {}", path.join(" → ")),
                span,
                "this child closes the cycle",
            )
            .with_help("a behavior hierarchy must be acyclic: a behavior cannot modulate its own ancestor");
            self.diags.push(d);
            for &b in &cycle.stack {
                self.behavior_ok[b] = false;
            }
        }
    }

    /// Sensors that depend on themselves through other sensors or priority rulesets.
    pub(super) fn sensor_cycles(&mut self) {
        let n = self.model.variables.len();
        // Edges: sensor → state variables it reads (directly, or through a priority ruleset).
        let mut edges: Vec<Vec<usize>> = vec![Vec::new(); n];
        for (i, v) in self.model.variables.iter().enumerate() {
            if let VarKind::Sensor(expr) = &v.kind {
                let mut leaves = Vec::new();
                expr.leaves(&mut leaves);
                for l in leaves {
                    match l {
                        Leaf::Var(x) => edges[i].push(x as usize),
                        Leaf::Priority(b) => {
                            if let Some(p) = &self.model.behaviors[b as usize].priority {
                                let mut vars = Vec::new();
                                for r in &p.rules.rules {
                                    r.antecedent.reads(&mut vars);
                                }
                                edges[i].extend(vars.into_iter().map(|x| x.0 as usize));
                            }
                        }
                        Leaf::X => {}
                    }
                }
            }
        }
        for cycle in cycles(&edges) {
            let path: Vec<&str> = cycle.path().map(|v| self.model.variables[v].name.as_str()).collect();
            let d = Diagnostic::error(
                CheckCode::SensorCycle,
                format!("sensor cycle: {}", path.join(" → ")),
                self.model.variables[cycle.to].span,
                "depends on itself",
            )
            .with_help("a sensor may read only inputs and lower sensors");
            self.diags.push(d);
        }
    }
}
