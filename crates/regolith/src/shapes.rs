//! Builders of grain beds in a box: hexagonal close packing (the seed's), square lattice, and
//! random non-overlapping placement (seeded), mono- or polydisperse.

/// Grain arrangement of a bed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Packing {
    /// Hexagonal close packing: rows 2r apart horizontally, sqrt(3) r vertically, odd rows
    /// shifted by r.
    Hexagonal,
    /// Square lattice of pitch 2r.
    Square,
    /// Random sequential placement without overlap.
    Random,
}

/// Scenario keywords of the packings.
pub const PACKING_NAMES: [&str; 3] = ["hcp", "square", "random"];

impl Packing {
    /// Packing by scenario keyword.
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "hcp" | "hexagonal" => Some(Packing::Hexagonal),
            "square" => Some(Packing::Square),
            "random" => Some(Packing::Random),
            _ => None,
        }
    }
}

/// A bed request: the box `[0, length] x [0, depth]`, grain radii in `[radius_min,
/// radius_max]` (equal for a monodisperse bed), a relative gap between lattice neighbours.
#[derive(Clone, Copy, Debug)]
pub struct BedSpec {
    /// Box length [m].
    pub length: f64,
    /// Filled depth [m].
    pub depth: f64,
    /// Smallest radius [m].
    pub radius_min: f64,
    /// Largest radius [m].
    pub radius_max: f64,
    /// Arrangement.
    pub packing: Packing,
    /// Relative gap between lattice neighbours (centre spacing 2 r (1 + gap)).
    pub gap: f64,
    /// Seed of the random generator (random packing, polydisperse radii).
    pub seed: u64,
}

/// Small deterministic generator (SplitMix64) so beds are reproducible across platforms.
#[derive(Clone, Debug)]
pub struct SplitMix(u64);

impl SplitMix {
    /// Generator from a seed.
    pub fn new(seed: u64) -> Self {
        SplitMix(seed ^ 0x9E37_79B9_7F4A_7C15)
    }
    /// Next raw value.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Centres and radii of the grains of a bed.
pub fn bed(spec: &BedSpec) -> Vec<([f64; 2], f64)> {
    match spec.packing {
        Packing::Hexagonal => lattice(spec, true),
        Packing::Square => lattice(spec, false),
        Packing::Random => random(spec),
    }
}

fn lattice(spec: &BedSpec, hex: bool) -> Vec<([f64; 2], f64)> {
    // Lattices use the largest radius for the pitch; smaller grains sit in their sites.
    let r = spec.radius_max;
    let d = 2.0 * r * (1.0 + spec.gap);
    let dy = if hex { d * 3f64.sqrt() / 2.0 } else { d };
    let mut rng = SplitMix::new(spec.seed);
    let mut out = Vec::new();
    let mut row = 0usize;
    loop {
        let y = r + row as f64 * dy;
        if y + r > spec.depth + 1e-12 {
            break;
        }
        let x0 = r + if hex && row % 2 == 1 { d / 2.0 } else { 0.0 };
        let mut k = 0usize;
        loop {
            let x = x0 + k as f64 * d;
            if x + r > spec.length + 1e-12 {
                break;
            }
            let rad = radius(spec, &mut rng);
            out.push(([x, y], rad));
            k += 1;
        }
        row += 1;
    }
    out
}

fn radius(spec: &BedSpec, rng: &mut SplitMix) -> f64 {
    if spec.radius_max > spec.radius_min {
        spec.radius_min + (spec.radius_max - spec.radius_min) * rng.uniform()
    } else {
        spec.radius_max
    }
}

/// Random sequential addition with a cell grid: a fixed number of tries per grain, so it
/// terminates; it fills about half the area, enough for a bed that then settles.
fn random(spec: &BedSpec) -> Vec<([f64; 2], f64)> {
    let mut rng = SplitMix::new(spec.seed);
    let rmax = spec.radius_max;
    let cell = 2.0 * rmax;
    let ncx = (spec.length / cell) as usize + 1;
    let ncy = (spec.depth / cell) as usize + 1;
    let mut grid: Vec<Vec<usize>> = vec![Vec::new(); ncx * ncy];
    let mut out: Vec<([f64; 2], f64)> = Vec::new();
    let target =
        (spec.length * spec.depth / (std::f64::consts::PI * rmax * rmax) * 0.8) as usize + 1;
    let mut misses = 0usize;
    while misses < 200 * target.max(1) && out.len() < target * 2 {
        let r = radius(spec, &mut rng);
        let x = r + (spec.length - 2.0 * r) * rng.uniform();
        let y = r + (spec.depth - 2.0 * r) * rng.uniform();
        if spec.length < 2.0 * r || spec.depth < 2.0 * r {
            break;
        }
        let (cx, cy) = (
            ((x / cell) as usize).min(ncx - 1),
            ((y / cell) as usize).min(ncy - 1),
        );
        let mut free = true;
        'scan: for yy in cy.saturating_sub(1)..(cy + 2).min(ncy) {
            for xx in cx.saturating_sub(1)..(cx + 2).min(ncx) {
                for &o in &grid[yy * ncx + xx] {
                    let ([ox, oy], or) = out[o];
                    let reach = r + or;
                    if (x - ox).powi(2) + (y - oy).powi(2) < reach * reach {
                        free = false;
                        break 'scan;
                    }
                }
            }
        }
        if free {
            grid[cy * ncx + cx].push(out.len());
            out.push(([x, y], r));
            misses = 0;
        } else {
            misses += 1;
            if misses > 2000 {
                break;
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(p: Packing) -> BedSpec {
        BedSpec {
            length: 0.2,
            depth: 0.05,
            radius_min: 0.002,
            radius_max: 0.002,
            packing: p,
            gap: 0.0,
            seed: 7,
        }
    }

    fn min_gap(b: &[([f64; 2], f64)]) -> f64 {
        let mut m = f64::INFINITY;
        for a in 0..b.len() {
            for c in a + 1..b.len() {
                let d = ((b[a].0[0] - b[c].0[0]).powi(2) + (b[a].0[1] - b[c].0[1]).powi(2)).sqrt();
                m = m.min(d - b[a].1 - b[c].1);
            }
        }
        m
    }

    #[test]
    fn packings_stay_in_box_and_do_not_overlap() {
        for p in [Packing::Hexagonal, Packing::Square, Packing::Random] {
            let b = bed(&spec(p));
            assert!(b.len() > 50, "{p:?}: {}", b.len());
            for &([x, y], r) in &b {
                assert!(
                    x - r >= -1e-12
                        && x + r <= 0.2 + 1e-12
                        && y - r >= -1e-12
                        && y + r <= 0.05 + 1e-12
                );
            }
            assert!(min_gap(&b) > -1e-12, "{p:?} overlaps");
        }
    }

    #[test]
    fn hexagonal_count_matches_lattice() {
        // 50 per even row, 49 per odd row (shifted by r); rows sqrt(3) r apart fit 14 times
        // in 0.05 m: r + 13 sqrt(3) r + r = 49.0 mm.
        let b = bed(&spec(Packing::Hexagonal));
        assert_eq!(b.len(), 7 * 50 + 7 * 49);
    }

    #[test]
    fn random_is_reproducible_and_polydisperse() {
        let mut s = spec(Packing::Random);
        s.radius_min = 0.001;
        let a = bed(&s);
        let b = bed(&s);
        assert_eq!(a, b);
        assert!(a.iter().any(|g| g.1 < 0.0015) && a.iter().any(|g| g.1 > 0.0015));
    }
}
