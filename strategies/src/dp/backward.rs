//! Backward recursion over the stages, parallel over speed nodes (rayon), with the
//! value function kept whole or as checkpoints.
//!
//! V_k(p, v_i, g) = min over gears g' and next speed nodes j of
//!   E(v_i, v_j, g') + V_{k+1}(p + (i + j) dx, v_j, g') + c (g != g'),
//! subject to the lower spacing bound at every plant step inside the stage
//! (checked against the true lead) and V = +inf (BIG) outside the band. The next
//! state is always a node (see `grid`), so for a fixed transition the recursion is
//! an integer-shifted min-plus of one row: no interpolation.
//!
//! Memory: one stage holds nv * state_gears * nw f32 values. When all stages fit
//! the budget they are all kept; otherwise every K-th stage (K ~ sqrt(N)) is kept and
//! the stages between two checkpoints are recomputed when the forward pass reaches
//! them (about twice the backward work, ~sqrt(N) memory).

use super::grid::StateGrid;
use super::settings::DpSettings;
use super::stage_cost::{Transitions, BIG, BIG_THRESHOLD};
use rayon::prelude::*;

/// Terminal values: 0 inside the band and the terminal condition, BIG elsewhere.
pub fn terminal_stage(grid: &StateGrid, settings: &DpSettings) -> Vec<f32> {
    let k = grid.n_stages();
    let mut out = vec![BIG; grid.stage_len()];
    let t = settings.terminal;
    let lead = grid.lead_at_stage(k);
    for i in 0..grid.nv {
        let v = grid.v(i);
        if let Some(tol) = t.speed_tol_m_s {
            if (v - grid.lead_speed_end).abs() > tol + 1e-9 {
                continue;
            }
        }
        let (lo, hi) = grid.valid_slots(k, i);
        for w in lo.max(0)..=hi {
            let w = w as usize;
            let excess = lead - grid.pos(k, w) - grid.d_min - grid.h_min * v;
            if t.max_excess_gap_m.is_none_or(|m| excess <= m + 1e-9) {
                for g in 0..grid.state_gears {
                    out[grid.idx(i, g, w)] = 0.0;
                }
            }
        }
    }
    out
}

/// One backward step: `out` = V_k from `next` = V_{k+1}.
pub fn backward_stage(
    grid: &StateGrid,
    tr: &Transitions,
    shift_penalty_j: f64,
    k: usize,
    next: &[f32],
    out: &mut [f32],
) {
    let (nw, ng, m) = (grid.nw, grid.n_gears, grid.substeps);
    let lead0 = grid.lead_at_stage(k);
    // Largest position the ego may have at plant step n without violating the floor,
    // less the lead's own progress: p_n <= lead_n - d_min - h v_n - floor_n.
    let lead_sub: Vec<f64> = (0..=m).map(|n| lead0 + grid.lead_rel(k, n)).collect();
    let floor_sub: Vec<f64> = (0..=m).map(|n| grid.floor_at(k, n)).collect();
    let row_len = grid.state_gears * nw;
    let dbase = grid.base[k] - grid.base[k + 1];
    out.par_chunks_mut(row_len)
        .enumerate()
        .for_each(|(i, row)| {
            let (lo_i, hi_i) = grid.valid_slots(k, i);
            let mut acc = vec![BIG; ng * nw];
            if lo_i <= hi_i {
                for o in 0..grid.n_off {
                    let j = i as i64 + grid.off_min + o as i64;
                    if j < 0 || j >= grid.nv as i64 || !tr.any[i * grid.n_off + o] {
                        continue;
                    }
                    let j = j as usize;
                    let mut p_max = f64::INFINITY;
                    for n in 1..=m {
                        let (dx, vn) = tr.kin(grid, i, o, n);
                        let lim = lead_sub[n] - grid.d_min - grid.h_min * vn - floor_sub[n] - dx;
                        p_max = p_max.min(lim);
                    }
                    let w_max = (grid.slot(k, p_max) + 1e-6).floor() as i64;
                    let shift = dbase + (i + j) as i64;
                    let lo = lo_i.max(-shift);
                    let hi = hi_i.min(w_max).min(nw as i64 - 1 - shift);
                    if hi < lo {
                        continue;
                    }
                    let (lo, hi) = (lo as usize, hi as usize);
                    let off = (lo as i64 + shift) as usize;
                    let n = hi - lo + 1;
                    for g in 0..ng {
                        let e = tr.energy(grid, i, g, o);
                        if e >= BIG_THRESHOLD {
                            continue;
                        }
                        let b = grid.idx(j, grid.state_gear(g), 0);
                        let src = &next[b + off..b + off + n];
                        let dst = &mut acc[g * nw + lo..g * nw + lo + n];
                        for (d, s) in dst.iter_mut().zip(src) {
                            *d = d.min(e + s);
                        }
                    }
                }
            }
            for gs in 0..grid.state_gears {
                let dst = &mut row[gs * nw..(gs + 1) * nw];
                dst.fill(BIG);
                if lo_i > hi_i {
                    continue;
                }
                for w in lo_i as usize..=hi_i as usize {
                    let mut best = BIG;
                    for g in 0..ng {
                        let pen = if grid.state_gears > 1 && g != gs {
                            shift_penalty_j as f32
                        } else {
                            0.0
                        };
                        best = best.min(acc[g * nw + w] + pen);
                    }
                    dst[w] = if best >= BIG_THRESHOLD { BIG } else { best };
                }
            }
        });
}

/// The value function of a solved trip, whole or checkpointed.
pub struct Values {
    /// Kept stages: every stage, or every `every`-th stage and the last.
    kept: Vec<Option<Vec<f32>>>,
    every: usize,
    /// Recomputed stages between two checkpoints: (first stage, stages), the two
    /// most recently used (a plan's horizon may straddle a checkpoint).
    segments: Vec<(usize, Vec<Vec<f32>>)>,
    pub recomputed_stages: usize,
}

impl Values {
    pub fn solve(
        grid: &StateGrid,
        tr: &Transitions,
        settings: &DpSettings,
        memory_budget_bytes: usize,
    ) -> Values {
        let terminal = terminal_stage(grid, settings);
        Self::solve_from(grid, tr, settings, memory_budget_bytes, terminal)
    }

    /// The same recursion from given terminal values (e.g. [`terminal_stage`] plus
    /// a price on the final position, as `dp-mpc` uses).
    pub fn solve_from(
        grid: &StateGrid,
        tr: &Transitions,
        settings: &DpSettings,
        memory_budget_bytes: usize,
        terminal: Vec<f32>,
    ) -> Values {
        let n = grid.n_stages();
        let stage_bytes = grid.stage_len() * 4;
        let every = if (n + 1) * stage_bytes <= memory_budget_bytes {
            1
        } else {
            ((n as f64).sqrt().ceil() as usize).max(2)
        };
        let mut kept: Vec<Option<Vec<f32>>> = vec![None; n + 1];
        let mut next = terminal;
        let mut cur = vec![BIG; grid.stage_len()];
        for k in (0..n).rev() {
            backward_stage(grid, tr, settings.shift_penalty_j, k, &next, &mut cur);
            if k + 1 == n || (k + 1) % every == 0 {
                kept[k + 1] = Some(next.clone());
            }
            std::mem::swap(&mut next, &mut cur);
        }
        kept[0] = Some(next);
        Values {
            kept,
            every,
            segments: Vec::new(),
            recomputed_stages: 0,
        }
    }

    /// Whether every stage is held in memory.
    pub fn is_whole(&self) -> bool {
        self.every == 1
    }

    /// Bytes held by value tables now.
    pub fn bytes(&self) -> usize {
        let kept: usize = self.kept.iter().flatten().map(|v| v.len() * 4).sum();
        let seg: usize = self
            .segments
            .iter()
            .map(|(_, s)| s.iter().map(|v| v.len() * 4).sum::<usize>())
            .sum();
        kept + seg
    }

    /// V_k (recomputing the segment that holds it if it was not kept).
    pub fn stage(
        &mut self,
        grid: &StateGrid,
        tr: &Transitions,
        settings: &DpSettings,
        k: usize,
    ) -> &[f32] {
        let k = k.min(grid.n_stages());
        if self.kept[k].is_some() {
            return self.kept[k].as_deref().expect("checked");
        }
        let first = (k / self.every) * self.every + 1;
        let pos = match self.segments.iter().position(|(f, _)| *f == first) {
            Some(p) => p,
            None => {
                let top = ((first - 1) + self.every).min(grid.n_stages());
                let mut stages = vec![Vec::new(); top - first];
                let mut next = self.kept[top].clone().expect("checkpoint kept");
                for kk in (first..top).rev() {
                    let mut cur = vec![BIG; grid.stage_len()];
                    backward_stage(grid, tr, settings.shift_penalty_j, kk, &next, &mut cur);
                    next = cur.clone();
                    stages[kk - first] = cur;
                    self.recomputed_stages += 1;
                }
                if self.segments.len() >= 2 {
                    self.segments.remove(0);
                }
                self.segments.push((first, stages));
                self.segments.len() - 1
            }
        };
        let (f, s) = &self.segments[pos];
        &s[k - f]
    }
}
