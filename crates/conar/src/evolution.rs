//! The evolved PI Reasoning Control (ch. 7.2), an extension: a population of chromosomes, one
//! (Θ_k, ϕ_k) pair per PI column, applied in the reasoning control's risky situations and
//! selected for the strongest direction adjustments they cause. The parameters, and every
//! choice the text leaves open, are in [`EvolvedControlParams`].

use crate::params::{EvolvedControlParams, Fitness, ReasoningControlParams};
use crate::reasoning_control::ControlBranch;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

/// One individual: per column, the acceptance Θ_k and the dispersion ϕ_k it sets in a risky
/// situation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Chromosome {
    /// `[Θ_k, ϕ_k]` of each column.
    pub genes: Vec<[f64; 2]>,
}

impl Chromosome {
    fn random(columns: usize, params: &EvolvedControlParams, rng: &mut impl Rng) -> Self {
        let [a_lo, a_hi] = params.acceptance_range;
        let [d_lo, d_hi] = params.dispersion_range;
        let genes = (0..columns)
            .map(|_| [uniform(rng, a_lo, a_hi), uniform(rng, d_lo, d_hi)])
            .collect();
        Self { genes }
    }

    /// Every column the same pair (the devised control's Θ̃ and ϕ̃, for one).
    pub fn uniform(columns: usize, acceptance: f64, dispersion: f64) -> Self {
        Self {
            genes: vec![[acceptance, dispersion]; columns],
        }
    }
}

fn uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    if hi > lo {
        rng.random_range(lo..=hi)
    } else {
        lo
    }
}

/// The individual whose genes are in force and what it has caused so far.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Index in the population of the individual in force.
    pub individual: usize,
    /// Iterations observed so far.
    pub iterations: u32,
    /// The sum (mean fitness) or the largest (largest-turn fitness) |Δ direction| so far.
    pub score: f64,
}

/// What a finished generation achieved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerationRecord {
    /// The generation's number, counted from 0.
    pub generation: u64,
    /// The controller's iteration when the generation ended.
    pub iteration: u64,
    /// The largest fitness of the generation's individuals.
    pub best_fitness: f64,
    /// The mean fitness of the generation's individuals.
    pub mean_fitness: f64,
}

/// The population, the per-column Θ_k(n) and ϕ_k(n) in force, and the history of generations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EvolvedControl {
    /// Θ_k(n) of each column.
    pub acceptance: Vec<f64>,
    /// ϕ_k(n) of each column.
    pub dispersion: Vec<f64>,
    /// The individuals of the current generation.
    pub population: Vec<Chromosome>,
    /// The fitness of each individual of this generation, once evaluated.
    pub fitness: Vec<Option<f64>>,
    /// The individual being evaluated, if one is in force.
    pub evaluation: Option<Evaluation>,
    /// Generations completed.
    pub generation: u64,
    /// The best individual of the last completed generation, and its fitness.
    pub best: Option<(Chromosome, f64)>,
    /// One record per completed generation, oldest first.
    pub history: Vec<GenerationRecord>,
    rng: ChaCha8Rng,
}

impl EvolvedControl {
    /// A random first generation; Θ_k(0) = Θ̂ and ϕ_k(0) = ϕ̂ as in ch. 5.
    pub fn new(
        columns: usize,
        control: &ReasoningControlParams,
        params: &EvolvedControlParams,
        seed: u64,
    ) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let population = (0..params.population)
            .map(|_| Chromosome::random(columns, params, &mut rng))
            .collect();
        Self {
            acceptance: vec![control.acceptance_high; columns],
            dispersion: vec![control.dispersion_high; columns],
            population,
            fitness: vec![None; params.population],
            evaluation: None,
            generation: 0,
            best: None,
            history: Vec::new(),
            rng,
        }
    }

    /// The individual in force, if one is being evaluated.
    pub fn in_force(&self) -> Option<usize> {
        self.evaluation.as_ref().map(|e| e.individual)
    }

    /// One iteration of the control after ch. 5's branch was chosen: in a risky situation
    /// (ψ > ψ̄) the individual in force (the next one not yet evaluated, if none is) sets Θ_k
    /// and draws ϕ_k towards its genes, eqs. (22), (25) of ch. 5 with the genes in place of ϕ̃
    /// and Θ̃; otherwise each column returns to ϕ̂ and Θ̂ by those equations. Returns whether an
    /// evaluation started.
    pub fn update(&mut self, branch: ControlBranch, control: &ReasoningControlParams) -> bool {
        let started = branch == ControlBranch::ManyActive && self.evaluation.is_none();
        if started {
            let individual = self.fitness.iter().position(Option::is_none).unwrap_or(0);
            self.evaluation = Some(Evaluation {
                individual,
                iterations: 0,
                score: 0.0,
            });
        }
        let genes = match (branch, &self.evaluation) {
            (ControlBranch::ManyActive, Some(e)) => Some(&self.population[e.individual].genes),
            _ => None,
        };
        let c = control;
        for k in 0..self.acceptance.len() {
            let (phi, theta) = (&mut self.dispersion[k], &mut self.acceptance[k]);
            match (branch, genes) {
                (ControlBranch::ManyActive, Some(genes)) => {
                    let [gene_theta, gene_phi] = genes[k];
                    *phi += c.alpha1 * (gene_phi - *phi);
                    *theta = gene_theta;
                }
                (ControlBranch::FewActive, _) => {
                    *phi += c.alpha2 * (c.dispersion_high - *phi);
                    *theta += c.beta1 * (c.acceptance_high - *theta);
                }
                _ => {
                    *phi += c.alpha3 * (c.dispersion_high - *phi);
                    *theta = c.acceptance_high;
                }
            }
        }
        started
    }

    /// One iteration's direction adjustment (eq. 7) while an individual is in force: when its
    /// evaluation is complete it gets its fitness, and when every individual has one the
    /// generation ends. Returns whether a generation ended.
    pub fn observe(
        &mut self,
        direction: f64,
        iteration: u64,
        params: &EvolvedControlParams,
    ) -> bool {
        let Some(e) = &mut self.evaluation else {
            return false;
        };
        let turn = direction.abs();
        e.score = match params.fitness {
            Fitness::MeanTurn => e.score + turn,
            Fitness::LargestTurn => e.score.max(turn),
        };
        e.iterations += 1;
        if e.iterations < params.evaluation_iterations {
            return false;
        }
        let fitness = match params.fitness {
            Fitness::MeanTurn => e.score / f64::from(e.iterations),
            Fitness::LargestTurn => e.score,
        };
        self.fitness[e.individual] = Some(fitness);
        self.evaluation = None;
        if self.fitness.iter().all(Option::is_some) {
            self.next_generation(iteration, params);
            return true;
        }
        false
    }

    /// Ranks the generation, keeps the elite, and breeds the rest: two tournament winners,
    /// uniform crossover of column pairs, Gaussian mutation within the genes' ranges.
    fn next_generation(&mut self, iteration: u64, params: &EvolvedControlParams) {
        let fitness: Vec<f64> = self.fitness.iter().map(|f| f.unwrap_or(0.0)).collect();
        let mut ranked: Vec<usize> = (0..fitness.len()).collect();
        ranked.sort_by(|&a, &b| fitness[b].total_cmp(&fitness[a]).then(a.cmp(&b)));
        let best = ranked[0];
        self.history.push(GenerationRecord {
            generation: self.generation,
            iteration,
            best_fitness: fitness[best],
            mean_fitness: fitness.iter().sum::<f64>() / fitness.len() as f64,
        });
        self.best = Some((self.population[best].clone(), fitness[best]));
        let mut next: Vec<Chromosome> = ranked[..params.elite]
            .iter()
            .map(|&i| self.population[i].clone())
            .collect();
        while next.len() < self.population.len() {
            let a = self.tournament(&fitness, params.tournament);
            let b = self.tournament(&fitness, params.tournament);
            let child = self.child(a, b, params);
            next.push(child);
        }
        self.population = next;
        self.fitness.fill(None);
        self.generation += 1;
    }

    /// The fittest of `size` individuals drawn at random (ties to the first drawn).
    fn tournament(&mut self, fitness: &[f64], size: usize) -> usize {
        let mut winner = self.rng.random_range(0..fitness.len());
        for _ in 1..size {
            let other = self.rng.random_range(0..fitness.len());
            if fitness[other] > fitness[winner] {
                winner = other;
            }
        }
        winner
    }

    fn child(&mut self, a: usize, b: usize, params: &EvolvedControlParams) -> Chromosome {
        let ranges = [params.acceptance_range, params.dispersion_range];
        let genes = (0..self.acceptance.len())
            .map(|k| {
                let parent = if self.rng.random_bool(0.5) { a } else { b };
                let mut pair = self.population[parent].genes[k];
                for (gene, [lo, hi]) in pair.iter_mut().zip(ranges) {
                    if self.rng.random_bool(params.mutation_rate) {
                        *gene = self.mutated(*gene, lo, hi, params.mutation_scale);
                    }
                }
                pair
            })
            .collect();
        Chromosome { genes }
    }

    fn mutated(&mut self, gene: f64, lo: f64, hi: f64, scale: f64) -> f64 {
        let sd = scale * (hi - lo);
        let step = match Normal::new(0.0, sd) {
            Ok(normal) if sd > 0.0 => normal.sample(&mut self.rng),
            _ => 0.0,
        };
        (gene + step).clamp(lo, hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reasoning_control::ReasoningControl;

    fn params() -> EvolvedControlParams {
        EvolvedControlParams {
            enabled: true,
            population: 6,
            evaluation_iterations: 4,
            ..EvolvedControlParams::default()
        }
    }

    /// A tournament draws `size` individuals (with replacement) and keeps the fittest, the first
    /// drawn of equals: with fitness 0, 1, ..., 5 (individual j has fitness j) the winner is the
    /// largest index drawn; with equal fitness, the first drawn. The draws are read from a copy
    /// of the generator.
    #[test]
    fn a_tournament_keeps_the_fittest_drawn_and_the_first_of_equals() {
        let mut e = EvolvedControl::new(2, &ReasoningControlParams::default(), &params(), 9);
        let rising = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        for size in [1, 3] {
            let mut copy = e.rng.clone();
            let drawn: Vec<usize> = (0..size).map(|_| copy.random_range(0..6)).collect();
            let best = *drawn.iter().max().unwrap();
            assert_ne!(best, 0, "{drawn:?}");
            assert_eq!(e.tournament(&rising, size), best, "{drawn:?}");
        }
        let mut copy = e.rng.clone();
        let first = copy.random_range(0..6usize);
        assert_eq!(e.tournament(&[1.0; 6], 3), first);
    }

    /// A gene's mutation adds the stream's Gaussian step, N(0, scale·(hi − lo)), and keeps the
    /// result within [lo, hi]: with scale 0.1 on [0, 10], sd = 1; the stream's next draws are
    /// read from a copy of the generator, so the steps are known before they are taken. A
    /// normal draw of sd 2 is twice the same draw of sd 1 (rand_distr scales a standard one).
    #[test]
    fn a_mutation_adds_the_streams_gaussian_step_within_the_range() {
        let mut e = EvolvedControl::new(2, &ReasoningControlParams::default(), &params(), 5);
        let mut copy = e.rng.clone();
        let normal = Normal::new(0.0, 1.0).unwrap();
        let steps: Vec<f64> = (0..3).map(|_| normal.sample(&mut copy)).collect();
        assert!(steps.iter().all(|s| s.abs() < 5.0));
        assert_eq!(e.mutated(5.0, 0.0, 10.0, 0.1), 5.0 + steps[0]);
        assert_eq!(e.mutated(2.5, 0.0, 10.0, 0.1), 2.5 + steps[1]);
        // From the top of the range, a step up is held at hi.
        let top = e.mutated(10.0, 0.0, 10.0, 0.1);
        assert_eq!(top, (10.0 + steps[2]).min(10.0));
        // The width is hi − lo: scale 0.1 on [10, 30] is sd = 2, twice the stream's N(0, 1).
        let step = normal.sample(&mut copy);
        assert_eq!(e.mutated(20.0, 10.0, 30.0, 0.1), 20.0 + 2.0 * step);
        // No step at all (scale 0, or a range of no width) leaves the gene and takes nothing
        // from the stream: the next mutation gets the next draw.
        assert_eq!(e.mutated(5.0, 0.0, 10.0, 0.0), 5.0);
        assert_eq!(e.mutated(4.0, 4.0, 4.0, 0.1), 4.0);
        let step = normal.sample(&mut copy);
        assert_eq!(e.mutated(5.0, 0.0, 10.0, 0.1), 5.0 + step);
    }

    /// A gene's range of no width gives its one value and takes nothing from the stream.
    #[test]
    fn a_range_of_no_width_draws_nothing() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut copy = rng.clone();
        assert_eq!(uniform(&mut rng, 0.4, 0.4), 0.4);
        assert_eq!(rng.random::<u64>(), copy.random::<u64>());
    }

    #[test]
    fn the_first_generation_is_random_within_the_ranges() {
        let p = params();
        let e = EvolvedControl::new(22, &ReasoningControlParams::default(), &p, 1);
        assert_eq!(e.population.len(), 6);
        let all: Vec<[f64; 2]> = e.population.iter().flat_map(|c| c.genes.clone()).collect();
        assert_eq!(all.len(), 6 * 22);
        assert!(
            all.iter()
                .all(|[t, d]| (0.05..=0.63).contains(t) && (0.007..=0.4).contains(d))
        );
        assert!(
            all.windows(2).any(|w| w[0] != w[1]),
            "not one value repeated"
        );
        assert_eq!(e.acceptance, vec![0.63; 22]);
        assert_eq!(e.dispersion, vec![0.4; 22]);
    }

    #[test]
    fn devised_genes_follow_chapter_5_column_by_column() {
        // With every individual at (Θ̃, ϕ̃), each column follows eqs. (22) and (25) of ch. 5
        // exactly as the single Θ(n), ϕ(n) of the devised control does.
        let rc = ReasoningControlParams::default();
        let p = params();
        let mut e = EvolvedControl::new(3, &rc, &p, 2);
        for c in &mut e.population {
            *c = Chromosome::uniform(3, rc.acceptance_low, rc.dispersion_low);
        }
        let mut devised = ReasoningControl::new(&rc);
        let branches = [
            ControlBranch::ManyActive,
            ControlBranch::ManyActive,
            ControlBranch::FewActive,
            ControlBranch::Ordinary,
            ControlBranch::ManyActive,
            ControlBranch::FewActive,
        ];
        for branch in branches {
            e.update(branch, &rc);
            devised.apply(branch, &rc);
            for k in 0..3 {
                assert_eq!(e.dispersion[k].to_bits(), devised.dispersion.to_bits());
                assert_eq!(e.acceptance[k].to_bits(), devised.acceptance.to_bits());
            }
        }
    }

    #[test]
    fn a_risky_situation_applies_the_genes_in_force() {
        let rc = ReasoningControlParams::default();
        let p = params();
        let mut e = EvolvedControl::new(2, &rc, &p, 3);
        e.population[0] = Chromosome {
            genes: vec![[0.1, 0.05], [0.5, 0.3]],
        };
        assert!(e.update(ControlBranch::ManyActive, &rc));
        assert_eq!(e.in_force(), Some(0));
        assert_eq!(e.acceptance, vec![0.1, 0.5]);
        // ϕ_k = ϕ̂ + α1 (gene − ϕ̂) = 0.4 + 0.9 (0.05 − 0.4) and 0.4 + 0.9 (0.3 − 0.4).
        assert!((e.dispersion[0] - 0.085).abs() < 1e-15);
        assert!((e.dispersion[1] - 0.31).abs() < 1e-15);
        // Ordinary: Θ_k = Θ̂ and ϕ_k += α3 (ϕ̂ − ϕ_k).
        assert!(!e.update(ControlBranch::Ordinary, &rc));
        assert_eq!(e.acceptance, vec![0.63, 0.63]);
        assert!((e.dispersion[0] - (0.085 + 0.4 * (0.4 - 0.085))).abs() < 1e-15);
    }

    #[test]
    fn fitness_is_the_mean_or_largest_turn_over_the_evaluation() {
        let rc = ReasoningControlParams::default();
        for (fitness, expected) in [(Fitness::MeanTurn, 2.5), (Fitness::LargestTurn, 4.0)] {
            let p = EvolvedControlParams {
                fitness,
                ..params()
            };
            let mut e = EvolvedControl::new(2, &rc, &p, 4);
            e.update(ControlBranch::ManyActive, &rc);
            for (i, turn) in [1.0, -2.0, 3.0, -4.0].into_iter().enumerate() {
                assert!(!e.observe(turn, i as u64, &p));
            }
            assert_eq!(e.fitness[0], Some(expected));
            assert_eq!(e.in_force(), None);
            // The next risky situation evaluates the next individual.
            e.update(ControlBranch::ManyActive, &rc);
            assert_eq!(e.in_force(), Some(1));
        }
    }

    /// Evaluates generation after generation with a turn that grows as a column's Θ gene nears
    /// 0.3 and its ϕ gene nears 0.1: the selection must raise the mean fitness it selects on.
    #[test]
    fn generations_raise_the_fitness_they_select_on() {
        let rc = ReasoningControlParams::default();
        let p = EvolvedControlParams {
            population: 16,
            evaluation_iterations: 1,
            mutation_rate: 0.2,
            ..params()
        };
        let mut e = EvolvedControl::new(4, &rc, &p, 5);
        let mut iteration = 0;
        while e.generation < 30 {
            e.update(ControlBranch::ManyActive, &rc);
            let genes = &e.population[e.in_force().unwrap()].genes;
            let turn: f64 = genes
                .iter()
                .map(|[t, d]| 10.0 - 10.0 * (t - 0.3).abs() - 10.0 * (d - 0.1).abs())
                .sum();
            iteration += 1;
            e.observe(turn, iteration, &p);
        }
        let first = &e.history[0];
        let last = e.history.last().unwrap();
        assert_eq!(e.history.len(), 30);
        assert!(
            last.mean_fitness > first.mean_fitness + 5.0,
            "{first:?} -> {last:?}"
        );
        // The elite is kept, and the evaluation is deterministic: the best never falls.
        for w in e.history.windows(2) {
            assert!(w[1].best_fitness >= w[0].best_fitness, "{w:?}");
        }
        let (best, fitness) = e.best.clone().unwrap();
        assert_eq!(fitness, last.best_fitness);
        assert!(
            best.genes.iter().all(|[t, _]| (t - 0.3).abs() < 0.15),
            "{best:?}"
        );
    }

    /// A generation ends when all 6 individuals have their fitness (4 iterations each), and
    /// the next one has 6 again: the elite and as many children as make up the rest. The
    /// history records the generation's best and mean fitness.
    #[test]
    fn a_new_generation_is_as_large_as_the_last() {
        let rc = ReasoningControlParams::default();
        let p = params();
        let mut e = EvolvedControl::new(2, &rc, &p, 7);
        let mut ended = 0;
        for i in 0..6 * 4 {
            e.update(ControlBranch::ManyActive, &rc);
            // Individual k turns k + 1 degrees at every iteration: its fitness is k + 1.
            let turn = (e.in_force().unwrap() + 1) as f64;
            ended += usize::from(e.observe(turn, i, &p));
        }
        assert_eq!((ended, e.generation), (1, 1));
        assert_eq!(e.population.len(), 6);
        assert_eq!(e.fitness, vec![None; 6]);
        // The generation's record: the best 6, the mean (1 + 2 + ... + 6)/6 = 3.5.
        let record = &e.history[0];
        assert_eq!((record.best_fitness, record.mean_fitness), (6.0, 3.5));
    }

    #[test]
    fn the_same_seed_evolves_the_same_population() {
        let rc = ReasoningControlParams::default();
        let p = params();
        let run = || {
            let mut e = EvolvedControl::new(3, &rc, &p, 6);
            for i in 0..200 {
                e.update(ControlBranch::ManyActive, &rc);
                e.observe((i % 7) as f64, i, &p);
            }
            e
        };
        assert_eq!(run(), run());
    }
}
