//! Calibration and design optimisation (README.md "Calibration and design optimisation"):
//! a plan file ([`plan`]), an optional Sobol screening pass ([`sobol`]), then CMA-ES in
//! ask/tell form ([`cmaes`]) on the unit cube of the parameters; every generation is a list
//! of candidates, each run on every packing seed of the plan. This module decides what to
//! run and scores what ran; the CLI runs each generation as a sweep and writes the files.
//!
//! [`State`] is everything a calibration has learnt: the CMA-ES state, the history and the
//! counters. It is saved after each generation; `next` is a pure function of it, so a killed
//! calibration asks for the very same candidates again and the sweep resumes their runs.

pub mod cmaes;
pub mod loss;
pub mod plan;
pub mod profile;
pub mod rng;
pub mod sobol;

use cmaes::CmaEs;
use loss::RunScore;
use plan::{Goal, Plan};
use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// Which pass a generation belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Phase {
    /// The Saltelli design of the Sobol screening.
    Screening,
    /// A CMA-ES population.
    Cmaes,
}

impl Phase {
    /// Name in history.csv.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Screening => "screening",
            Phase::Cmaes => "cmaes",
        }
    }
}

/// One evaluated candidate (all its seeds).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Eval {
    /// Generation (0-based).
    pub generation: usize,
    /// Position in the generation.
    pub candidate: usize,
    /// Pass.
    pub phase: Phase,
    /// Point in the unit cube.
    pub unit: Vec<f64>,
    /// Parameter values.
    pub values: Vec<f64>,
    /// Loss of each seed's run.
    #[serde(deserialize_with = "nan::vec")]
    pub seed_losses: Vec<f64>,
    /// Mean loss over the seeds.
    #[serde(deserialize_with = "nan::one")]
    pub loss: f64,
    /// Standard error of that mean (sample std / sqrt(seeds)); NaN with one seed.
    #[serde(deserialize_with = "nan::one")]
    pub noise: f64,
    /// Mean constraint violation (0: feasible).
    #[serde(deserialize_with = "nan::one")]
    pub violation: f64,
}

impl Eval {
    /// The ranking key: feasible first, then the smaller violation, then the smaller loss
    /// (Deb's feasibility rules).
    pub fn rank_key(&self) -> (f64, f64) {
        (self.violation, self.loss)
    }
}

/// Orders two evaluations by [`Eval::rank_key`].
pub fn better(a: &Eval, b: &Eval) -> std::cmp::Ordering {
    let (ka, kb) = (a.rank_key(), b.rank_key());
    ka.0.total_cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
}

/// A generation to run.
#[derive(Clone, Debug, PartialEq)]
pub struct Generation {
    /// Index (0-based).
    pub index: usize,
    /// Pass.
    pub phase: Phase,
    /// Candidates in the unit cube (inside it: CMA-ES samples are mirrored at the faces).
    pub units: Vec<Vec<f64>>,
    /// Parameter values of each candidate.
    pub values: Vec<Vec<f64>>,
    /// Distinct parameter vectors (integer parameters can make candidates equal): what runs.
    pub points: Vec<Vec<f64>>,
    /// The point of each candidate.
    pub point_of: Vec<usize>,
    /// The CMA-ES state the generation was asked from (told when it is scored).
    pub cma: Option<CmaEs>,
}

impl Generation {
    /// Runs of this generation: points x seeds.
    pub fn runs(&self, plan: &Plan) -> usize {
        self.points.len() * plan.seeds.len()
    }
}

/// Everything a calibration has learnt (saved as `state.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// The plan file's text: a calibration continues only under the same plan.
    pub plan_text: String,
    /// Generations scored.
    pub generation: usize,
    /// Runs done.
    pub runs: usize,
    /// Whether the screening pass is done (or not asked for).
    pub screening_done: bool,
    /// (S_i, S_Ti) of each parameter from the screening.
    #[serde(deserialize_with = "nan::pairs")]
    pub sensitivity: Option<Vec<(f64, f64)>>,
    /// CMA-ES state after the last scored generation.
    pub cma: Option<CmaEs>,
    /// Every evaluation.
    pub history: Vec<Eval>,
    /// Why it stopped, once it has.
    pub stopped: Option<String>,
}

/// JSON has no NaN: serde_json writes it as `null`; these read `null` back as NaN, so a
/// state with a NaN (the noise of a one-seed candidate) loads again.
mod nan {
    use serde::{Deserialize, Deserializer};

    fn f(x: Option<f64>) -> f64 {
        x.unwrap_or(f64::NAN)
    }

    pub fn one<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Option::<f64>::deserialize(d).map(f)
    }

    pub fn vec<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        Vec::<Option<f64>>::deserialize(d).map(|v| v.into_iter().map(f).collect())
    }

    #[allow(clippy::type_complexity)]
    pub fn pairs<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<(f64, f64)>>, D::Error> {
        Option::<Vec<(Option<f64>, Option<f64>)>>::deserialize(d)
            .map(|o| o.map(|v| v.into_iter().map(|(a, b)| (f(a), f(b))).collect()))
    }
}

/// Mirrors `u` into [0, 1] (a triangle wave), the bound handling of the CMA-ES samples.
pub fn reflect(u: f64) -> f64 {
    let r = u.rem_euclid(2.0);
    if r > 1.0 {
        2.0 - r
    } else {
        r
    }
}

impl State {
    /// A fresh calibration of `plan` (read from `plan_text`).
    pub fn new(plan: &Plan, plan_text: &str) -> State {
        State {
            plan_text: plan_text.to_string(),
            generation: 0,
            runs: 0,
            screening_done: plan.method.screening == 0,
            sensitivity: None,
            cma: None,
            history: Vec::new(),
            stopped: None,
        }
    }

    /// Whether a saved state (`state.json`, perhaps edited or corrupt) fits `plan`: its
    /// CMA-ES state ([`CmaEs::check`]), every evaluation's and the sensitivities' length the
    /// plan's parameter count, runs within the budget. `Err` says what is wrong.
    pub fn check(&self, plan: &Plan) -> Result<(), String> {
        let d = plan.parameters.len();
        if let Some(cma) = &self.cma {
            cma.check(d, plan.stop.budget)?;
        }
        if let Some(s) = &self.sensitivity {
            if s.len() != d {
                return Err(format!(
                    "sensitivity has {} entries; the plan has {d} parameters",
                    s.len()
                ));
            }
        }
        for (k, e) in self.history.iter().enumerate() {
            if e.unit.len() != d || e.values.len() != d {
                return Err(format!(
                    "history[{k}] has {} unit coordinates and {} values; the plan has {d} \
                     parameters",
                    e.unit.len(),
                    e.values.len()
                ));
            }
        }
        if self.runs > plan.stop.budget {
            return Err(format!(
                "runs = {}: more than the budget of {}",
                self.runs, plan.stop.budget
            ));
        }
        Ok(())
    }

    /// The best evaluation so far.
    pub fn best(&self) -> Option<&Eval> {
        self.history.iter().min_by(|a, b| better(a, b))
    }

    /// The next generation, or `Err(reason)` when a stop rule holds.
    pub fn next(&self, plan: &Plan) -> Result<Generation, String> {
        if let Some(why) = &self.stopped {
            return Err(why.clone());
        }
        let d = plan.parameters.len();
        let (phase, units, cma) = if !self.screening_done {
            let n = plan.method.screening;
            (Phase::Screening, sobol::saltelli(n, d), None)
        } else {
            let cma = self.cma.clone().unwrap_or_else(|| {
                let mean = self.best().map_or_else(|| vec![0.5; d], |b| b.unit.clone());
                CmaEs::new(
                    mean,
                    plan.method.sigma0,
                    plan.method.population,
                    plan.method.seed,
                )
            });
            let units = cma
                .ask()
                .into_iter()
                .map(|x| x.into_iter().map(reflect).collect())
                .collect();
            (Phase::Cmaes, units, Some(cma))
        };
        let values: Vec<Vec<f64>> = units
            .iter()
            .map(|u: &Vec<f64>| {
                plan.parameters
                    .iter()
                    .zip(u)
                    .map(|(p, &x)| p.value(x))
                    .collect()
            })
            .collect();
        let mut points: Vec<Vec<f64>> = Vec::new();
        let point_of = values
            .iter()
            .map(|v| match points.iter().position(|p| p == v) {
                Some(k) => k,
                None => {
                    points.push(v.clone());
                    points.len() - 1
                }
            })
            .collect();
        let g = Generation {
            index: self.generation,
            phase,
            units,
            values,
            points,
            point_of,
            cma,
        };
        let need = g.runs(plan);
        if self.runs + need > plan.stop.budget {
            return Err(format!(
                "budget: generation {} needs {need} runs, {} of the budget of {} are left",
                g.index + 1,
                plan.stop.budget - self.runs.min(plan.stop.budget),
                plan.stop.budget
            ));
        }
        Ok(g)
    }

    /// Scores generation `g` from its runs (`scores[point][seed]`) and moves on: the history
    /// grows, CMA-ES is told, the stop rules are checked.
    pub fn tell(&mut self, plan: &Plan, g: Generation, scores: &[Vec<RunScore>]) {
        let first = self.history.len();
        for (k, (unit, values)) in g.units.iter().zip(&g.values).enumerate() {
            let runs = &scores[g.point_of[k]];
            let n = runs.len() as f64;
            let seed_losses: Vec<f64> = runs.iter().map(|r| r.loss).collect();
            let loss = seed_losses.iter().sum::<f64>() / n;
            let noise = if runs.len() > 1 {
                let var = seed_losses.iter().map(|l| (l - loss).powi(2)).sum::<f64>() / (n - 1.0);
                (var / n).sqrt()
            } else {
                f64::NAN
            };
            let violation = runs.iter().map(|r| r.violation).sum::<f64>() / n;
            self.history.push(Eval {
                generation: g.index,
                candidate: k,
                phase: g.phase,
                unit: unit.clone(),
                values: values.clone(),
                seed_losses,
                loss,
                noise,
                violation,
            });
        }
        self.runs += g.runs(plan);
        self.generation += 1;
        let evals = &self.history[first..];
        match g.phase {
            Phase::Screening => {
                let f: Vec<f64> = evals.iter().map(|e| e.loss).collect();
                let (n, d) = (plan.method.screening, plan.parameters.len());
                self.sensitivity = Some(sobol::indices(&f, n, d));
                self.screening_done = true;
            }
            Phase::Cmaes => {
                let mut cma = g.cma.expect("a CMA-ES generation carries its state");
                let mut order: Vec<usize> = (0..evals.len()).collect();
                order.sort_by(|&a, &b| better(&evals[a], &evals[b]).then(a.cmp(&b)));
                cma.tell_ranked(&g.units, &order);
                if cma.spread() < plan.stop.sigma {
                    self.stopped = Some(format!(
                        "sigma: the search spread {:.3e} is below stop.sigma = {}",
                        cma.spread(),
                        plan.stop.sigma
                    ));
                }
                self.cma = Some(cma);
            }
        }
        if let (Goal::Fit(_), Some(b)) = (&plan.goal, self.best()) {
            if b.loss < plan.stop.tolerance {
                self.stopped = Some(format!(
                    "tolerance: the best loss {:.3e} is below stop.tolerance = {}",
                    b.loss, plan.stop.tolerance
                ));
            }
        }
    }

    /// `history.csv`: one row per evaluation (shortest round-trip numbers).
    pub fn history_csv(&self, plan: &Plan) -> String {
        let mut s = String::from("generation,candidate,phase");
        for p in &plan.parameters {
            let _ = write!(s, ",{}", p.key);
        }
        let what = match plan.goal {
            Goal::Fit(_) => "loss",
            Goal::Design(..) => "objective",
        };
        let _ = write!(s, ",{what},noise,violation");
        for seed in &plan.seeds {
            let _ = write!(s, ",{what}_seed_{seed}");
        }
        s.push('\n');
        let sign = match &plan.goal {
            Goal::Design(o, _) if o.maximise => -1.0,
            _ => 1.0,
        };
        for e in &self.history {
            let _ = write!(s, "{},{},{}", e.generation, e.candidate, e.phase.name());
            for v in &e.values {
                let _ = write!(s, ",{v}");
            }
            let _ = write!(s, ",{},{},{}", sign * e.loss, e.noise, e.violation);
            for l in &e.seed_losses {
                let _ = write!(s, ",{}", sign * l);
            }
            s.push('\n');
        }
        s
    }
}

/// The sweep file of a generation: zip mode, every point once per seed (point-major), the
/// plan's `[set]` under `[set]`. `base` is written as given (a built-in or an absolute path).
pub fn sweep_toml(plan: &Plan, base: &str, points: &[Vec<f64>]) -> String {
    let quote = |s: &str| toml::Value::String(s.to_string()).to_string();
    let mut s = format!(
        "# generated by regolith calibrate\nbase = {}\nmode = \"zip\"\n",
        quote(base)
    );
    if let Some(rft) = &plan.surrogate {
        s.push_str("model = \"rft\"\n\n[rft]\n");
        for (k, v) in rft {
            let _ = writeln!(s, "{} = {v}", quote(k));
        }
    }
    s.push_str("\n[vary]\n");
    for (i, p) in plan.parameters.iter().enumerate() {
        let vals: Vec<String> = points
            .iter()
            .flat_map(|v| std::iter::repeat_n(p.toml(v[i]).to_string(), plan.seeds.len()))
            .collect();
        let _ = writeln!(s, "{} = [{}]", quote(&p.key), vals.join(", "));
    }
    let seeds: Vec<String> = points
        .iter()
        .flat_map(|_| plan.seeds.iter().map(|x| x.to_string()))
        .collect();
    let _ = writeln!(s, "{} = [{}]", quote(&plan.seed_key), seeds.join(", "));
    if !plan.set.is_empty() {
        s.push_str("\n[set]\n");
        for (k, v) in &plan.set {
            let _ = writeln!(s, "{} = {v}", quote(k));
        }
    }
    s
}

#[cfg(test)]
mod tests;
