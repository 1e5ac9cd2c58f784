//! Linear sloshing modal solver: MODEL.md section 4, the `modal` parameter source of the trammel
//! pendulum (paper eqs 30 and 35-37).
//!
//! The liquid segment of a tank cross-section (an ellipse `y^2/a^2 + z^2/b^2 = 1` filled to a flat
//! free surface, or a rectangle) carries a velocity potential `phi` with
//!
//! * `Laplace(phi) = 0` in the liquid,
//! * `d phi / d n = 0` on the wetted wall,
//! * `d phi / d z = (omega^2 / g) phi` on the free surface `Gamma_f` (`-l <= y <= l`).
//!
//! Its finite-element weak form is `K phi = lambda M_f phi`, `lambda = omega^2 / g`, with `K` the
//! stiffness (Laplacian) matrix of the liquid mesh and `M_f` the mass matrix of the free surface only.
//! The interior unknowns are condensed out (`S = K_ff - K_fi K_ii^-1 K_if`, a banded Cholesky of
//! `K_ii`), and `S phi_f = lambda M_f phi_f` is solved with a Cholesky factor of `M_f` and a dense
//! symmetric eigen-decomposition.
//!
//! Only the antisymmetric modes (odd in `y`) are excited by lateral acceleration, so only the half
//! domain `y >= 0` is meshed, with `phi = 0` on the symmetry line `y = 0`. This halves the problem
//! and removes the constant `lambda = 0` mode.
//!
//! With the modes normalised on `Gamma_f`, the participating (effective) mass of mode `n` per unit
//! tank length, as a fraction of the liquid mass, is
//! `m_n / m = (omega_n^2 / g) (int phi_n y dy)^2 / (int phi_n^2 dy) / area`, and the discrete modes
//! satisfy the sum rule `sum_n (m_n / m) g / omega_n^2 = (2 l^3 / 3) / area` exactly (up to
//! round-off), because `y` lies in the finite-element space of the surface.
//!
//! The pendulum takes `omega_1` (eq 30/37: `b_p = g / (omega_1^2 z_r^2)`) and `m_p = m_1` (eqs
//! 35-36); that mapping lives with the pendulum, not here. This module is pure physics: no I/O.
//!
//! # Mesh
//!
//! A structured map of the unit square `(s, t)` onto the half segment: `t = 0` is the free surface
//! (`y = s l`), `t = 1` is the wetted wall (nodes exactly on the ellipse, at the angle
//! `theta = s alpha` from the bottom, `y = a sin theta`, `z = -b cos theta`), `s = 0` the symmetry
//! line; straight chords join `(s, 0)` to `(s, 1)`. For the ellipse the side `s = 1` collapses into
//! the surface-wall corner, so the mesh there is a fan around the corner, the only place the
//! potential may be singular (above half fill the corner is obtuse). The `s` spacing is graded
//! toward that corner, `s = 1 - (1 - xi)^grading`; with `grading = 2` P2 converges at the full
//! fourth order on the half-full circle (error ratio about 15 per halving; 10 without grading).
//! When the liquid is deeper than the surface half-width, the `t` spacing is stretched toward the
//! free surface (see `depth_stretch`), since the modes decay with depth over a length of order `l`.
//! Each mapped cell is split into two triangles (one in the fan column). P2 elements are
//! isoparametric: curved, with their wall mid-nodes on the ellipse too.
//!
//! # Default mesh, accuracy and cost
//!
//! [`ModalOptions::default`]: P2, `n_surface = 16`, `n_depth = 8`, `grading = 2` (537 nodes,
//! 32 surface unknowns). Measured relative error of `omega_1^2` against the finest mesh of the
//! sweep (P2 64 x 32, grading 2): half-full circle 4.1e-6 (also 4.1e-6 against the extrapolated
//! limit 1.3557269475 of `omega^2 R / g`); for `a/b = 1` and `a/b = 2` at fill heights 0.02 to 0.95
//! at most 2.0e-4 (7.5e-4 at 0.98); first-mode mass fraction within 7.6e-5 over 0.02 to 0.95
//! (1.8e-4 at 0.98); `sweep_default_mesh_accuracy` in `tests/modal.rs` asserts these figures
//! (scripts/test.sh runs it). The cost of one solve is measured by the criterion bench
//! `modal/ellipse_default_mesh` (benches/studies.rs; docs/benchmarks.md).

use nalgebra::{DMatrix, DVector, SymmetricEigen};
use std::fmt;

/// Mesh and discretisation options of the modal solver.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalOptions {
    /// Number of elements (cells) along the half free surface, `0 <= y <= l`. At least 1.
    pub n_surface: usize,
    /// Number of elements (cells) from the free surface to the wall (or to the bottom of a
    /// rectangle). At least 1.
    pub n_depth: usize,
    /// Polynomial order of the Lagrange triangles: 1 (linear) or 2 (quadratic, isoparametric).
    pub order: u8,
    /// Grading exponent `q >= 1` of the cell spacing toward the surface-wall corner,
    /// `s = 1 - (1 - xi)^q`; 1 is uniform.
    pub grading: f64,
}

impl Default for ModalOptions {
    /// The default mesh: P2, 16 x 8 cells, grading 2 (accuracy and cost in the module
    /// documentation).
    fn default() -> Self {
        ModalOptions {
            n_surface: 16,
            n_depth: 8,
            order: 2,
            grading: 2.0,
        }
    }
}

/// Size of the mesh actually solved (half domain `y >= 0`).
#[derive(Debug, Clone, PartialEq)]
pub struct MeshInfo {
    /// Number of distinct nodes, including the Dirichlet nodes on the symmetry line.
    pub nodes: usize,
    /// Number of triangles.
    pub elements: usize,
    /// Number of free-surface unknowns (surface nodes with `y > 0`) = number of modes computed.
    pub surface_nodes: usize,
    /// Polynomial order of the elements (1 or 2).
    pub order: u8,
}

/// Antisymmetric sloshing modes of a liquid segment.
#[derive(Debug, Clone, PartialEq)]
pub struct SloshModes {
    /// Natural circular frequencies [rad/s] of the antisymmetric modes, ascending. All discrete
    /// modes are returned; only the lowest few are resolved by the mesh.
    pub omega: Vec<f64>,
    /// Effective (participating) mass of each mode under lateral excitation, as a fraction of the
    /// liquid mass [-] (same order as `omega`).
    pub mass_fraction: Vec<f64>,
    /// Half-width `l` of the free surface [m].
    pub surface_half_width: f64,
    /// Liquid cross-section area [m^2] (exact, not the mesh area).
    pub area: f64,
    /// The mesh that was solved.
    pub mesh: MeshInfo,
}

/// Invalid input to, or failure of, the modal solver.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalError {
    /// Human-readable description naming the offending value and its limit.
    pub message: String,
}

impl ModalError {
    fn new(message: String) -> Self {
        ModalError { message }
    }
}

impl fmt::Display for ModalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ModalError {}

/// Antisymmetric sloshing modes of an elliptic tank `y^2/a^2 + z^2/b^2 = 1`.
///
/// * `a` — horizontal semi-axis [m], finite and > 0;
/// * `b` — vertical semi-axis [m], finite and > 0;
/// * `height_fraction` — fill-height fraction `D_h = h / (2 b)` in (0, 1); the free surface is at
///   `z = b (2 D_h - 1)` from the centre.
pub fn ellipse_modes(
    a: f64,
    b: f64,
    height_fraction: f64,
    opts: &ModalOptions,
) -> Result<SloshModes, ModalError> {
    check_length("a", a)?;
    check_length("b", b)?;
    if !height_fraction.is_finite() || height_fraction <= 0.0 || height_fraction >= 1.0 {
        return Err(ModalError::new(format!(
            "height_fraction = {height_fraction} is outside (0, 1)"
        )));
    }
    check_options(opts)?;
    ellipse_solve(a, b, height_fraction, opts).map(|r| r.0)
}

/// Ellipse solve after validation; also returns the mesh area.
fn ellipse_solve(
    a: f64,
    b: f64,
    height_fraction: f64,
    opts: &ModalOptions,
) -> Result<(SloshModes, f64), ModalError> {
    let cos_alpha = 1.0 - 2.0 * height_fraction;
    let alpha = cos_alpha.acos();
    let zs = -b * cos_alpha;
    let l = a * alpha.sin();
    let area = a * b * (alpha - alpha.sin() * cos_alpha);
    if !(l > 0.0 && area > 0.0 && b + zs > 0.0) {
        return Err(ModalError::new(format!(
            "height_fraction = {height_fraction} is too close to 0 or 1 to mesh \
             (free-surface half-width {l} m, area {area} m^2)"
        )));
    }
    let map = move |s: f64, t: f64| {
        let th = s * alpha;
        let (fy, fz) = (s * l, zs);
        let (wy, wz) = (a * th.sin(), -b * th.cos());
        ((1.0 - t) * fy + t * wy, (1.0 - t) * fz + t * wz)
    };
    solve(&map, true, l, b + zs, area, opts)
}

/// Antisymmetric sloshing modes of a rectangular tank section.
///
/// * `width` — tank width `w` [m] (free surface spans `-w/2 <= y <= w/2`), finite and > 0;
/// * `depth` — liquid depth `h` [m], finite and > 0.
///
/// Analytic reference: `omega_n^2 = k_n g tanh(k_n h)`, `k_n = (2n - 1) pi / w`.
pub fn rectangle_modes(
    width: f64,
    depth: f64,
    opts: &ModalOptions,
) -> Result<SloshModes, ModalError> {
    check_length("width", width)?;
    check_length("depth", depth)?;
    check_options(opts)?;
    let l = 0.5 * width;
    let map = move |s: f64, t: f64| (s * l, -t * depth);
    solve(&map, false, l, depth, width * depth, opts).map(|r| r.0)
}

fn check_length(name: &str, v: f64) -> Result<(), ModalError> {
    if !v.is_finite() || v <= 0.0 {
        Err(ModalError::new(format!(
            "{name} = {v} must be finite and > 0"
        )))
    } else {
        Ok(())
    }
}

/// Largest number of banded-factor entries accepted (about 400 MB of f64).
const MAX_BAND_ENTRIES: usize = 50_000_000;

fn check_options(o: &ModalOptions) -> Result<(), ModalError> {
    if o.n_surface < 1 {
        return Err(ModalError::new(format!(
            "n_surface = {} must be >= 1",
            o.n_surface
        )));
    }
    if o.n_depth < 1 {
        return Err(ModalError::new(format!(
            "n_depth = {} must be >= 1",
            o.n_depth
        )));
    }
    if o.order != 1 && o.order != 2 {
        return Err(ModalError::new(format!(
            "order = {} must be 1 or 2",
            o.order
        )));
    }
    if !o.grading.is_finite() || !(1.0..=4.0).contains(&o.grading) {
        return Err(ModalError::new(format!(
            "grading = {} is outside [1, 4]",
            o.grading
        )));
    }
    // Rough size guard (before allocating anything): interior nodes times band width.
    let p = o.order as usize;
    let rows = o.n_depth.saturating_mul(p).saturating_add(1);
    let cols = o.n_surface.saturating_mul(p).saturating_add(1);
    let band = rows.saturating_mul(p).saturating_add(p + 1);
    if rows.saturating_mul(cols).saturating_mul(band) > MAX_BAND_ENTRIES {
        return Err(ModalError::new(format!(
            "mesh n_surface = {} x n_depth = {} (order {}) is too large: band storage would exceed {} entries",
            o.n_surface, o.n_depth, o.order, MAX_BAND_ENTRIES
        )));
    }
    Ok(())
}

/// Kind of a mesh node.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Unused,
    Dirichlet,
    Interior,
    Surface,
}

/// Symmetric positive-definite band matrix, lower band stored row by row:
/// entry (i, j), `i - bw <= j <= i`, at `i * (bw + 1) + (j + bw - i)`.
struct Band {
    n: usize,
    bw: usize,
    a: Vec<f64>,
}

impl Band {
    fn new(n: usize, bw: usize) -> Self {
        Band {
            n,
            bw,
            a: vec![0.0; n * (bw + 1)],
        }
    }
    #[inline]
    fn idx(&self, i: usize, j: usize) -> usize {
        i * (self.bw + 1) + (j + self.bw - i)
    }
    /// Adds `v` to entry (i, j) of the lower triangle (requires `j <= i`).
    #[inline]
    fn add(&mut self, i: usize, j: usize, v: f64) {
        let k = self.idx(i, j);
        self.a[k] += v;
    }
    /// In-place Cholesky factorisation `A = L L^T` (Cholesky-Banachiewicz).
    fn factor(&mut self) -> Result<(), ModalError> {
        let bw = self.bw;
        for i in 0..self.n {
            let j0 = i.saturating_sub(bw);
            for j in j0..=i {
                let k0 = j0.max(j.saturating_sub(bw));
                let ri = self.idx(i, k0);
                let rj = self.idx(j, k0);
                let len = j - k0;
                let mut sum = self.a[self.idx(i, j)];
                for k in 0..len {
                    sum -= self.a[ri + k] * self.a[rj + k];
                }
                if i == j {
                    if sum.is_nan() || sum <= 0.0 {
                        return Err(ModalError::new(format!(
                            "interior stiffness matrix is not positive definite (pivot {i} = {sum:e})"
                        )));
                    }
                    let d = sum.sqrt();
                    let id = self.idx(i, i);
                    self.a[id] = d;
                } else {
                    let d = self.a[self.idx(j, j)];
                    let id = self.idx(i, j);
                    self.a[id] = sum / d;
                }
            }
        }
        Ok(())
    }
    /// Solves `L L^T x = b` in place after [`Band::factor`].
    fn solve(&self, x: &mut [f64]) {
        let bw = self.bw;
        for i in 0..self.n {
            let j0 = i.saturating_sub(bw);
            let r = self.idx(i, j0);
            let mut s = x[i];
            for (k, j) in (j0..i).enumerate() {
                s -= self.a[r + k] * x[j];
            }
            x[i] = s / self.a[self.idx(i, i)];
        }
        for i in (0..self.n).rev() {
            let xi = x[i] / self.a[self.idx(i, i)];
            x[i] = xi;
            let j0 = i.saturating_sub(bw);
            let r = self.idx(i, j0);
            for (k, j) in (j0..i).enumerate() {
                x[j] -= self.a[r + k] * xi;
            }
        }
    }
}

/// 7-point, degree-5 rule on the reference triangle (Dunavant): (xi, eta, weight), weights sum to
/// the reference area 1/2.
fn quadrature() -> [(f64, f64, f64); 7] {
    let (a1, b1, w1) = (
        0.059_715_871_789_770,
        0.470_142_064_105_115,
        0.132_394_152_788_506,
    );
    let (a2, b2, w2) = (
        0.797_426_985_353_087,
        0.101_286_507_323_456,
        0.125_939_180_544_827,
    );
    [
        (1.0 / 3.0, 1.0 / 3.0, 0.5 * 0.225),
        (b1, b1, 0.5 * w1),
        (a1, b1, 0.5 * w1),
        (b1, a1, 0.5 * w1),
        (b2, b2, 0.5 * w2),
        (a2, b2, 0.5 * w2),
        (b2, a2, 0.5 * w2),
    ]
}

/// Derivatives (d/dxi, d/deta) of the Lagrange shape functions of order `p` at (xi, eta).
/// Node order: vertices 1, 2, 3, then (P2) mid-nodes of edges 12, 23, 31.
fn shape_grad(p: usize, x: f64, e: f64, d: &mut [(f64, f64); 6]) {
    if p == 1 {
        d[0] = (-1.0, -1.0);
        d[1] = (1.0, 0.0);
        d[2] = (0.0, 1.0);
    } else {
        let l1 = 1.0 - x - e;
        d[0] = (1.0 - 4.0 * l1, 1.0 - 4.0 * l1);
        d[1] = (4.0 * x - 1.0, 0.0);
        d[2] = (0.0, 4.0 * e - 1.0);
        d[3] = (4.0 * (l1 - x), -4.0 * x);
        d[4] = (4.0 * e, 4.0 * x);
        d[5] = (-4.0 * e, 4.0 * (l1 - e));
    }
}

/// Exponential stretching `c` of the depth coordinate, `t = (e^(c xi) - 1) / (e^c - 1)`, chosen so
/// that the first cell below the free surface is `rho` times the uniform one (`c / (e^c - 1) = rho`)
/// when the liquid is deeper than the surface half-width (`rho = l / depth < 1`); 0 (uniform)
/// otherwise. The modes decay with depth over a length of order `l`.
fn depth_stretch(rho: f64) -> f64 {
    if rho.is_nan() || rho >= 1.0 {
        return 0.0;
    }
    let f = |c: f64| c / c.exp_m1() - rho; // decreasing in c
                                           // Capped: at c = 50 the first cell is already 50 e^-50 (2e-20) of the uniform one.
    if f(50.0) > 0.0 {
        return 50.0;
    }
    let (mut lo, mut hi) = (0.0f64, 50.0f64);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Builds the mesh of the map `(s, t) -> (y, z)`, assembles, condenses and solves.
/// `collapse`: the side `s = 1` is a single point (the surface-wall corner).
/// Also returns the (full-domain) area of the mesh, a check of the geometry.
fn solve(
    map: &dyn Fn(f64, f64) -> (f64, f64),
    collapse: bool,
    l: f64,
    depth: f64,
    area: f64,
    opts: &ModalOptions,
) -> Result<(SloshModes, f64), ModalError> {
    let p = opts.order as usize;
    let (ns, nd) = (opts.n_surface, opts.n_depth);
    let (imax, jmax) = (p * ns, p * nd);
    let (ni, nj) = (imax + 1, jmax + 1);

    // Parameter values on the (half-)grid.
    let s_cell: Vec<f64> = (0..=ns)
        .map(|i| 1.0 - (1.0 - i as f64 / ns as f64).powf(opts.grading))
        .collect();
    let c = depth_stretch(l / depth);
    let t_cell: Vec<f64> = (0..=nd)
        .map(|j| {
            let x = j as f64 / nd as f64;
            if c == 0.0 {
                x
            } else {
                (c * x).exp_m1() / c.exp_m1()
            }
        })
        .collect();
    let refine = |c: &[f64]| -> Vec<f64> {
        if p == 1 {
            return c.to_vec();
        }
        let mut v = Vec::with_capacity(2 * c.len() - 1);
        for k in 0..c.len() {
            v.push(c[k]);
            if k + 1 < c.len() {
                v.push(0.5 * (c[k] + c[k + 1]));
            }
        }
        v
    };
    let s_grid = refine(&s_cell);
    let t_grid = refine(&t_cell);

    let key = |i: usize, j: usize| -> usize {
        if collapse && i == imax {
            imax * nj
        } else {
            i * nj + j
        }
    };

    // Element connectivity in grid keys.
    let mut elems: Vec<[usize; 6]> = Vec::with_capacity(2 * ns * nd);
    let nloc = if p == 1 { 3 } else { 6 };
    for ci in 0..ns {
        for cj in 0..nd {
            let (i0, j0) = (p * ci, p * cj);
            let g = |a: usize, b: usize| key(i0 + a, j0 + b);
            if collapse && ci == ns - 1 {
                // Fan triangle at the corner: (0,0), corner, (0,p).
                if p == 1 {
                    elems.push([g(0, 0), g(1, 0), g(0, 1), 0, 0, 0]);
                } else {
                    elems.push([g(0, 0), g(2, 0), g(0, 2), g(1, 0), g(1, 2), g(0, 1)]);
                }
            } else if p == 1 {
                elems.push([g(0, 0), g(1, 0), g(1, 1), 0, 0, 0]);
                elems.push([g(0, 0), g(1, 1), g(0, 1), 0, 0, 0]);
            } else {
                elems.push([g(0, 0), g(2, 0), g(2, 2), g(1, 0), g(2, 1), g(1, 1)]);
                elems.push([g(0, 0), g(2, 2), g(0, 2), g(1, 1), g(1, 2), g(0, 1)]);
            }
        }
    }

    // Classify and number the nodes: interior unknowns column by column (small band), surface
    // unknowns by increasing y.
    let mut kind = vec![Kind::Unused; ni * nj];
    for e in &elems {
        for &k in &e[..nloc] {
            let (i, j) = (k / nj, k % nj);
            kind[k] = if i == 0 {
                Kind::Dirichlet
            } else if j == 0 {
                Kind::Surface
            } else {
                Kind::Interior
            };
        }
    }
    let mut id = vec![usize::MAX; ni * nj];
    let (mut n_int, mut n_surf, mut n_nodes) = (0usize, 0usize, 0usize);
    let mut surf_y: Vec<f64> = Vec::new();
    for k in 0..ni * nj {
        match kind[k] {
            Kind::Unused => {}
            Kind::Dirichlet => n_nodes += 1,
            Kind::Interior => {
                id[k] = n_int;
                n_int += 1;
                n_nodes += 1;
            }
            Kind::Surface => {
                id[k] = n_surf;
                n_surf += 1;
                n_nodes += 1;
                surf_y.push(map(s_grid[k / nj], 0.0).0);
            }
        }
    }

    // Band width of the interior block.
    let mut bw = 0usize;
    for e in &elems {
        for &ka in &e[..nloc] {
            for &kb in &e[..nloc] {
                if kind[ka] == Kind::Interior && kind[kb] == Kind::Interior && id[ka] > id[kb] {
                    bw = bw.max(id[ka] - id[kb]);
                }
            }
        }
    }

    // Assembly.
    let mut kii = Band::new(n_int, bw);
    let mut kff = DMatrix::<f64>::zeros(n_surf, n_surf);
    // Coupling K_if stored per surface column: (interior row, value).
    let mut kif: Vec<Vec<(usize, f64)>> = vec![Vec::new(); n_surf];
    let quad = quadrature();
    let quad1 = [(1.0 / 3.0, 1.0 / 3.0, 0.5)];
    let qpts: &[(f64, f64, f64)] = if p == 1 { &quad1 } else { &quad };
    let mut mesh_area = 0.0;
    let mut orient = 0.0f64;
    let mut dn = [(0.0, 0.0); 6];
    for e in &elems {
        let xy: Vec<(f64, f64)> = e[..nloc]
            .iter()
            .map(|&k| map(s_grid[k / nj], t_grid[k % nj]))
            .collect();
        let mut ke = [[0.0f64; 6]; 6];
        for &(xi, eta, w) in qpts {
            shape_grad(p, xi, eta, &mut dn);
            let (mut j11, mut j12, mut j21, mut j22) = (0.0, 0.0, 0.0, 0.0);
            for a in 0..nloc {
                j11 += xy[a].0 * dn[a].0; // dy/dxi
                j12 += xy[a].0 * dn[a].1; // dy/deta
                j21 += xy[a].1 * dn[a].0; // dz/dxi
                j22 += xy[a].1 * dn[a].1; // dz/deta
            }
            let det = j11 * j22 - j12 * j21;
            if orient == 0.0 {
                orient = det.signum();
            }
            if (det * orient).is_nan() || det * orient <= 0.0 {
                return Err(ModalError::new(format!(
                    "mesh is folded (Jacobian {det:e}); n_surface = {}, n_depth = {}, grading = {}",
                    opts.n_surface, opts.n_depth, opts.grading
                )));
            }
            mesh_area += w * det.abs();
            // Physical gradients: [d/dy, d/dz] = J^-T [d/dxi, d/deta].
            let mut g = [(0.0, 0.0); 6];
            for a in 0..nloc {
                let (dx, de) = dn[a];
                g[a] = ((j22 * dx - j21 * de) / det, (-j12 * dx + j11 * de) / det);
            }
            let f = w * det.abs();
            for a in 0..nloc {
                for b in 0..nloc {
                    ke[a][b] += f * (g[a].0 * g[b].0 + g[a].1 * g[b].1);
                }
            }
        }
        for a in 0..nloc {
            let ka = e[a];
            for b in 0..nloc {
                let kb = e[b];
                let v = ke[a][b];
                match (kind[ka], kind[kb]) {
                    (Kind::Interior, Kind::Interior) if id[kb] <= id[ka] => {
                        kii.add(id[ka], id[kb], v)
                    }
                    (Kind::Surface, Kind::Surface) => kff[(id[ka], id[kb])] += v,
                    (Kind::Interior, Kind::Surface) => kif[id[kb]].push((id[ka], v)),
                    _ => {}
                }
            }
        }
    }

    // Free-surface mass matrix (straight surface, mid-nodes at the midpoints: exact formulas).
    let mut mf = DMatrix::<f64>::zeros(n_surf, n_surf);
    for ci in 0..ns {
        let k: Vec<usize> = (0..=p).map(|a| key(p * ci + a, 0)).collect();
        let h = map(s_grid[k[p] / nj], 0.0).0 - map(s_grid[k[0] / nj], 0.0).0;
        let local: &[&[f64]] = if p == 1 {
            &[&[2.0 / 6.0, 1.0 / 6.0], &[1.0 / 6.0, 2.0 / 6.0]]
        } else {
            &[
                &[4.0 / 30.0, 2.0 / 30.0, -1.0 / 30.0],
                &[2.0 / 30.0, 16.0 / 30.0, 2.0 / 30.0],
                &[-1.0 / 30.0, 2.0 / 30.0, 4.0 / 30.0],
            ]
        };
        for a in 0..=p {
            for b in 0..=p {
                if kind[k[a]] == Kind::Surface && kind[k[b]] == Kind::Surface {
                    mf[(id[k[a]], id[k[b]])] += h * local[a][b];
                }
            }
        }
    }

    // Static condensation S = K_ff - K_fi K_ii^-1 K_if, one column at a time.
    kii.factor()?;
    let mut s_mat = kff;
    let mut col = vec![0.0; n_int];
    for c in 0..n_surf {
        col.iter_mut().for_each(|v| *v = 0.0);
        for &(r, v) in &kif[c] {
            col[r] += v;
        }
        kii.solve(&mut col);
        for (m, list) in kif.iter().enumerate() {
            let dot: f64 = list.iter().map(|&(r, v)| v * col[r]).sum();
            s_mat[(m, c)] -= dot;
        }
    }
    let s_mat = 0.5 * (&s_mat + s_mat.transpose());

    // Generalised eigenproblem S x = lambda M_f x via M_f = L L^T.
    let chol = mf.clone().cholesky().ok_or_else(|| {
        ModalError::new("free-surface mass matrix is not positive definite".to_string())
    })?;
    let lmat = chol.l();
    // C = L^-1 S L^-T.
    let y1 = lmat
        .solve_lower_triangular(&s_mat)
        .ok_or_else(|| ModalError::new("singular free-surface mass factor".to_string()))?;
    let c = lmat
        .solve_lower_triangular(&y1.transpose())
        .ok_or_else(|| ModalError::new("singular free-surface mass factor".to_string()))?;
    let c = 0.5 * (&c + c.transpose());
    let eig = SymmetricEigen::new(c);
    let mut order: Vec<usize> = (0..n_surf).collect();
    order.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));

    let lt = lmat.transpose();
    let yv = DVector::from_vec(surf_y);
    let my = &mf * &yv;
    let mut omega = Vec::with_capacity(n_surf);
    let mut mass_fraction = Vec::with_capacity(n_surf);
    for &k in &order {
        let lam = eig.eigenvalues[k];
        if !lam.is_finite() || lam <= 0.0 {
            return Err(ModalError::new(format!(
                "non-positive sloshing eigenvalue omega^2/g = {lam:e}"
            )));
        }
        // phi = L^-T v, normalised so that int_0^l phi^2 dy = phi^T M_f phi = 1.
        let v = eig.eigenvectors.column(k).into_owned();
        let phi = lt
            .solve_upper_triangular(&v)
            .ok_or_else(|| ModalError::new("singular free-surface mass factor".to_string()))?;
        let cy = phi.dot(&my); // int_0^l phi y dy
                               // Full surface (odd phi): (int phi y)^2 / int phi^2 = (2 cy)^2 / 2.
        omega.push((lam * crate::G).sqrt());
        mass_fraction.push(2.0 * lam * cy * cy / area);
    }

    Ok((
        SloshModes {
            omega,
            mass_fraction,
            surface_half_width: l,
            area,
            mesh: MeshInfo {
                nodes: n_nodes,
                elements: elems.len(),
                surface_nodes: n_surf,
                order: opts.order,
            },
        },
        2.0 * mesh_area,
    ))
}

#[cfg(test)]
mod unit {
    use super::*;

    fn dense(b: &Band) -> DMatrix<f64> {
        DMatrix::from_fn(b.n, b.n, |i, j| {
            let (r, c) = if j <= i { (i, j) } else { (j, i) };
            if r - c <= b.bw {
                b.a[b.idx(r, c)]
            } else {
                0.0
            }
        })
    }

    #[test]
    fn mesh_area_converges_to_exact_segment_area() {
        for &(a, b, d) in &[
            (1.0, 1.0, 0.5),
            (1.2361, 0.618, 0.05),
            (1.0705, 0.7137, 0.95),
        ] {
            let o = ModalOptions::default();
            let (m, area2) = ellipse_solve(a, b, d, &o).unwrap();
            let rel = (area2 - m.area).abs() / m.area;
            // Isoparametric P2: geometry error O(h^4) on the curved wall.
            assert!(
                rel < 1e-5,
                "a={a} b={b} D={d}: mesh area {area2} vs {} (rel {rel:e})",
                m.area
            );
            let p1 = ModalOptions { order: 1, ..o };
            let (m1, area1) = ellipse_solve(a, b, d, &p1).unwrap();
            let rel1 = (area1 - m1.area).abs() / m1.area;
            assert!(
                rel1 < 1e-2 && rel1 > rel,
                "P1 chord area rel error {rel1:e}"
            );
        }
    }

    #[test]
    fn band_cholesky_matches_dense_solve() {
        let n = 9;
        let bw = 3;
        let mut b = Band::new(n, bw);
        for i in 0..n {
            for j in i.saturating_sub(bw)..=i {
                let v = if i == j {
                    4.0 + i as f64
                } else {
                    -1.0 / (1 + i - j) as f64
                };
                b.add(i, j, v);
            }
        }
        let a = dense(&b);
        let rhs: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 1.0).collect();
        let mut x = rhs.clone();
        b.factor().unwrap();
        b.solve(&mut x);
        let r = &a * DVector::from_vec(x) - DVector::from_vec(rhs);
        assert!(r.norm() < 1e-12, "residual {}", r.norm());
    }
}
