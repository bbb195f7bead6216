//! The branch-and-bound search.
//!
//! Order of work: (1) the root relaxation, so that whatever the time limit cuts
//! off, the outcome carries a certified lower bound and hence a gap; (2) a dive
//! from every caller-supplied start restriction (e.g. the previous plan's gear
//! schedule shifted by one second, the gear schedule of a heuristic, each
//! constant gear), then the caller's polisher on the incumbent; (3) a dive
//! continued from the root's solution; (4) the tree, depth-first until an
//! incumbent exists and best-bound afterwards. A dive solves the relaxation,
//! fixes every violated set to the segment around its weighted mean (SOS2), its
//! largest member (SOS1), and rounds integers, then re-solves; any integral
//! relaxation solution is an incumbent. A node is pruned when its valid lower
//! bound reaches the incumbent minus the requested gap. A node whose relaxation
//! fails is split structurally (see [`super::branch::structural`]) with its
//! parent's bound, so a numerical failure costs nodes, not validity.

use super::branch::choose;
use super::relax::{RelaxResult, RelaxStatus, RelaxationBackend};
use super::{BnbOutcome, BnbSettings, BnbStatus, NodeSelection, Restriction};
use crate::milp::{Problem, SosKind, VarKind};
use std::time::{Duration, Instant};

struct Node {
    overrides: Restriction,
    bound: f64,
    depth: u32,
}

struct Search<'a> {
    p: &'a Problem,
    s: &'a BnbSettings,
    backend: &'a mut dyn RelaxationBackend,
    deadline: Option<Instant>,
    root_lb: Vec<f64>,
    root_ub: Vec<f64>,
    inc: Option<(f64, Vec<f64>, String)>,
    relaxations: u64,
    iterations: u64,
    failed: u64,
    timed_out: bool,
}

impl Search<'_> {
    fn time_left(&self) -> f64 {
        match self.deadline {
            None => f64::INFINITY,
            Some(d) => d.saturating_duration_since(Instant::now()).as_secs_f64(),
        }
    }
    fn out_of_time(&self) -> bool {
        self.deadline.is_some_and(|d| Instant::now() >= d)
    }
    fn bounds(&self, ov: &[(usize, f64, f64)]) -> (Vec<f64>, Vec<f64>) {
        let (mut lb, mut ub) = (self.root_lb.clone(), self.root_ub.clone());
        for &(j, l, u) in ov {
            lb[j] = lb[j].max(l);
            ub[j] = ub[j].min(u);
        }
        (lb, ub)
    }
    fn relax(&mut self, lb: &[f64], ub: &[f64]) -> RelaxResult {
        if lb.iter().zip(ub).any(|(l, u)| l > u) {
            return RelaxResult {
                status: RelaxStatus::Infeasible,
                x: vec![],
                objective: f64::NAN,
                lower_bound: f64::INFINITY,
                iterations: 0,
                detail: "empty bounds".into(),
            };
        }
        let t = self.time_left();
        let r = self.backend.solve(lb, ub, t);
        self.relaxations += 1;
        self.iterations += r.iterations as u64;
        match r.status {
            RelaxStatus::Failed => {
                self.failed += 1;
                if std::env::var_os("ECOSHIFT_BNB_DEBUG").is_some() {
                    eprintln!(
                        "relaxation failed: {} after {} iterations",
                        r.detail, r.iterations
                    );
                }
            }
            RelaxStatus::TimeLimit => self.timed_out = true,
            _ => {}
        }
        r
    }
    fn threshold(&self) -> f64 {
        match &self.inc {
            None => f64::INFINITY,
            Some((f, _, _)) => f - self.s.rel_gap * f.abs().max(1.0),
        }
    }
    fn offer(&mut self, r: &RelaxResult, source: &str) -> bool {
        if r.status != RelaxStatus::Solved
            || !self.p.is_integral(&r.x, self.s.int_tol, self.s.sos_tol)
            || self.p.max_violation(&r.x) > self.s.feas_tol
        {
            return false;
        }
        if self.inc.as_ref().map_or(true, |(f, _, _)| r.objective < *f) {
            self.inc = Some((r.objective, r.x.clone(), source.to_owned()));
        }
        true
    }

    /// Fix violated sets and integers around `x`; the restriction to add.
    fn rounding(&self, x: &[f64]) -> Restriction {
        let mut ov = vec![];
        let tol = self.s.sos_tol;
        for set in &self.p.sets {
            if set.satisfied(x, tol) {
                continue;
            }
            let vals: Vec<f64> = set.vars.iter().map(|&j| x[j].max(0.0)).collect();
            let keep: Vec<usize> = match set.kind {
                SosKind::Sos1 => {
                    let top = (0..vals.len())
                        .max_by(|&a, &b| vals[a].total_cmp(&vals[b]))
                        .unwrap_or(0);
                    vec![top]
                }
                SosKind::Sos2 => {
                    let total: f64 = vals.iter().sum::<f64>().max(1e-12);
                    let wbar: f64 = vals
                        .iter()
                        .zip(&set.weights)
                        .map(|(v, w)| v * w)
                        .sum::<f64>()
                        / total;
                    let n = set.weights.len();
                    let i = set.weights.partition_point(|&w| w <= wbar).clamp(1, n - 1);
                    vec![i - 1, i]
                }
            };
            for (pos, &j) in set.vars.iter().enumerate() {
                if !keep.contains(&pos) {
                    ov.push((j, 0.0, 0.0));
                }
            }
        }
        for (j, v) in self.p.vars.iter().enumerate() {
            if v.kind == VarKind::Integer && (x[j] - x[j].round()).abs() > self.s.int_tol {
                let r = x[j].round();
                ov.push((j, r, r));
            }
        }
        ov
    }

    /// Dive from a restriction; returns the first relaxation's result.
    fn dive(&mut self, start: &Restriction, source: &str) -> Option<RelaxResult> {
        self.dive_from(start, None, source)
    }

    /// Dive from a restriction whose relaxation may already be solved (`solved`);
    /// returns the first relaxation's result.
    fn dive_from(
        &mut self,
        start: &Restriction,
        mut solved: Option<RelaxResult>,
        source: &str,
    ) -> Option<RelaxResult> {
        let mut ov = start.clone();
        let mut first = None;
        for _ in 0..=self.s.dive_rounds {
            let r = match solved.take() {
                Some(r) => r,
                None if self.out_of_time() => break,
                None => {
                    let (lb, ub) = self.bounds(&ov);
                    self.relax(&lb, &ub)
                }
            };
            if r.status != RelaxStatus::Solved {
                break;
            }
            let done = self.offer(&r, source) || r.lower_bound >= self.threshold();
            let x = r.x.clone();
            if first.is_none() {
                first = Some(r);
            }
            if done {
                break;
            }
            ov.extend(self.rounding(&x));
        }
        first
    }
}

/// Maps an incumbent to a restriction worth diving from (e.g. its gears
/// re-chosen step by step), or `None` when it has nothing to offer; called
/// again after every improvement it brings (it bounds its own rounds).
pub type Polisher<'a> = &'a mut dyn FnMut(&[f64]) -> Option<Restriction>;

/// Solve `p` by branch-and-bound. `starts` are restrictions to dive from before
/// the tree (each yields an incumbent if its dive ends integral).
pub fn solve(
    p: &Problem,
    backend: &mut dyn RelaxationBackend,
    s: &BnbSettings,
    starts: &[Restriction],
) -> BnbOutcome {
    solve_with(p, backend, s, starts, None)
}

/// [`solve`] with a polisher: after the start dives, the incumbent is
/// polished (a dive from `polish(x)`) while that improves it.
pub fn solve_with(
    p: &Problem,
    backend: &mut dyn RelaxationBackend,
    s: &BnbSettings,
    starts: &[Restriction],
    mut polish: Option<Polisher<'_>>,
) -> BnbOutcome {
    let deadline = (s.time_limit_s.is_finite())
        .then(|| Instant::now() + Duration::from_secs_f64(s.time_limit_s.max(0.0)));
    let mut q = Search {
        p,
        s,
        backend,
        deadline,
        root_lb: p.vars.iter().map(|v| v.lb).collect(),
        root_ub: p.vars.iter().map(|v| v.ub).collect(),
        inc: None,
        relaxations: 0,
        iterations: 0,
        failed: 0,
        timed_out: false,
    };
    let root = {
        let (lb, ub) = (q.root_lb.clone(), q.root_ub.clone());
        q.relax(&lb, &ub)
    };
    if root.status != RelaxStatus::Infeasible {
        for (k, st) in starts.iter().enumerate() {
            if q.out_of_time() {
                break;
            }
            q.dive(st, &format!("start-{k}"));
        }
        while let (Some(f), Some((best, x, _))) = (polish.as_mut(), q.inc.as_ref()) {
            let best = *best;
            let Some(restriction) = f(x) else { break };
            if q.out_of_time() {
                break;
            }
            q.dive(&restriction, "polish");
            if q.inc.as_ref().map_or(true, |(g, _, _)| *g >= best) {
                break;
            }
        }
    }
    // The root node carries its bound even if the time runs out before the
    // tree reaches it, so the outcome's gap stays certified.
    let root_bound = match root.status {
        RelaxStatus::Solved => root.lower_bound,
        RelaxStatus::Infeasible => f64::INFINITY,
        RelaxStatus::Failed | RelaxStatus::TimeLimit => f64::NEG_INFINITY,
    };
    let mut root = Some(root);
    let mut open: Vec<Node> = vec![Node {
        overrides: vec![],
        bound: root_bound,
        depth: 0,
    }];
    // Bounds of subtrees we gave up on (failed relaxations) or pruned by the gap.
    let mut lost_bound = f64::INFINITY;
    let mut nodes = 0u64;
    let mut all_infeasible = true;
    let mut stopped: Option<BnbStatus> = None;
    while !open.is_empty() {
        if q.out_of_time() || q.timed_out {
            stopped = Some(BnbStatus::TimeLimit);
            break;
        }
        if nodes >= s.max_nodes {
            stopped = Some(BnbStatus::NodeLimit);
            break;
        }
        let pick = match (s.node_selection, q.inc.is_some()) {
            (NodeSelection::DepthFirst, _) | (NodeSelection::DepthThenBest, false) => {
                open.len() - 1
            }
            _ => (0..open.len())
                .min_by(|&a, &b| {
                    open[a]
                        .bound
                        .total_cmp(&open[b].bound)
                        .then(open[b].depth.cmp(&open[a].depth))
                })
                .unwrap_or(0),
        };
        let node = open.remove(pick);
        if node.bound >= q.threshold() {
            lost_bound = lost_bound.min(node.bound);
            continue;
        }
        nodes += 1;
        let (lb, ub) = q.bounds(&node.overrides);
        let r = match root.take() {
            // A dive handed a solved relaxation returns it as its first.
            Some(r) if s.root_dive && r.status == RelaxStatus::Solved => q
                .dive_from(&node.overrides, Some(r), "root-dive")
                .expect("the solved root is the dive's first relaxation"),
            Some(r) => r,
            None => q.relax(&lb, &ub),
        };
        match r.status {
            RelaxStatus::Infeasible => continue,
            RelaxStatus::Failed => {
                all_infeasible = false;
                // Split without a solution; give the subtree up only when
                // every set and integer is already decided.
                match super::branch::structural(p, &lb, &ub) {
                    Some(children) => {
                        for child in children.into_iter().rev() {
                            let mut ov = node.overrides.clone();
                            ov.extend(child);
                            open.push(Node {
                                overrides: ov,
                                bound: node.bound,
                                depth: node.depth + 1,
                            });
                        }
                    }
                    None => lost_bound = lost_bound.min(node.bound),
                }
                continue;
            }
            RelaxStatus::TimeLimit => {
                all_infeasible = false;
                open.push(node);
                stopped = Some(BnbStatus::TimeLimit);
                break;
            }
            RelaxStatus::Solved => all_infeasible = false,
        }
        let bound = node.bound.max(r.lower_bound);
        if bound >= q.threshold() {
            lost_bound = lost_bound.min(bound);
            continue;
        }
        if q.offer(&r, "tree") {
            continue;
        }
        match choose(p, &r.x, &lb, &ub, s.int_tol, s.sos_tol) {
            None => {
                // Integral but rejected as infeasible beyond feas_tol: a numerical
                // problem; the subtree's bound is kept as lost.
                lost_bound = lost_bound.min(bound);
            }
            Some([first, second]) => {
                for child in [second, first] {
                    let mut ov = node.overrides.clone();
                    ov.extend(child);
                    open.push(Node {
                        overrides: ov,
                        bound,
                        depth: node.depth + 1,
                    });
                }
            }
        }
    }
    let open_bound = open.iter().map(|n| n.bound).fold(f64::INFINITY, f64::min);
    let (objective, x, source) = match q.inc.take() {
        Some((f, x, src)) => (Some(f), Some(x), Some(src)),
        None => (None, None, None),
    };
    let bound = match objective {
        Some(f) => open_bound.min(lost_bound).min(f),
        None => open_bound.min(lost_bound),
    };
    let gap = objective.map(|f| ((f - bound) / f.abs().max(1.0)).max(0.0));
    let status = match (stopped, objective, gap) {
        (Some(st), _, _) => st,
        (None, None, _) if all_infeasible && q.failed == 0 => BnbStatus::Infeasible,
        (None, None, _) => BnbStatus::NumericalFailure,
        (None, Some(_), Some(g)) if g <= s.optimal_gap => BnbStatus::Optimal,
        (None, Some(_), Some(g)) if g <= s.rel_gap * 1.000001 => BnbStatus::GapReached,
        (None, Some(_), _) => BnbStatus::NumericalFailure,
    };
    BnbOutcome {
        status,
        x,
        objective,
        bound,
        gap,
        nodes,
        relaxations: q.relaxations,
        iterations: q.iterations,
        failed_relaxations: q.failed,
        incumbent_source: source,
    }
}
