//! Planar geometry: a small 2-vector type and convex-polygon operations used for body
//! outlines, contact detection and friction zones.

use std::ops::{Add, AddAssign, Mul, Neg, Sub, SubAssign};

/// A 2-vector (m, m/s, N, … depending on use).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Vec2 {
    /// First component.
    pub x: f64,
    /// Second component.
    pub y: f64,
}

impl Vec2 {
    /// Zero vector.
    pub const ZERO: Vec2 = Vec2 { x: 0.0, y: 0.0 };
    /// Construct from components.
    #[inline]
    pub const fn new(x: f64, y: f64) -> Self {
        Vec2 { x, y }
    }
    /// Unit vector at angle `a` (rad) from +x.
    #[inline]
    pub fn from_angle(a: f64) -> Self {
        let (s, c) = a.sin_cos();
        Vec2::new(c, s)
    }
    /// Dot product.
    #[inline]
    pub fn dot(self, o: Vec2) -> f64 {
        self.x * o.x + self.y * o.y
    }
    /// z-component of the 3D cross product (self × o).
    #[inline]
    pub fn cross(self, o: Vec2) -> f64 {
        self.x * o.y - self.y * o.x
    }
    /// ẑ × self (rotate +90°).
    #[inline]
    pub fn perp(self) -> Vec2 {
        Vec2::new(-self.y, self.x)
    }
    /// Euclidean norm √(x² + y²).
    ///
    /// Computed as `sqrt` of the squared norm, not with `hypot`: `hypot` guards against
    /// overflow beyond ~1e154, far outside any physical magnitude here, and costs several
    /// times more in the step (tire slip speed, path length, rest test).
    #[inline]
    pub fn norm(self) -> f64 {
        self.norm2().sqrt()
    }
    /// Squared norm.
    #[inline]
    pub fn norm2(self) -> f64 {
        self.x * self.x + self.y * self.y
    }
    /// Rotate by an angle given as (sin, cos).
    #[inline]
    pub fn rotate_sc(self, s: f64, c: f64) -> Vec2 {
        Vec2::new(c * self.x - s * self.y, s * self.x + c * self.y)
    }
    /// Rotate by −angle given as (sin, cos) (world → body when (s, c) is the heading).
    #[inline]
    pub fn unrotate_sc(self, s: f64, c: f64) -> Vec2 {
        Vec2::new(c * self.x + s * self.y, -s * self.x + c * self.y)
    }
    /// Both components finite.
    #[inline]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
    /// As an array.
    #[inline]
    pub fn to_array(self) -> [f64; 2] {
        [self.x, self.y]
    }
}

impl From<[f64; 2]> for Vec2 {
    fn from(a: [f64; 2]) -> Self {
        Vec2::new(a[0], a[1])
    }
}
impl Add for Vec2 {
    type Output = Vec2;
    #[inline]
    fn add(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x + o.x, self.y + o.y)
    }
}
impl Sub for Vec2 {
    type Output = Vec2;
    #[inline]
    fn sub(self, o: Vec2) -> Vec2 {
        Vec2::new(self.x - o.x, self.y - o.y)
    }
}
impl Neg for Vec2 {
    type Output = Vec2;
    #[inline]
    fn neg(self) -> Vec2 {
        Vec2::new(-self.x, -self.y)
    }
}
impl Mul<f64> for Vec2 {
    type Output = Vec2;
    #[inline]
    fn mul(self, k: f64) -> Vec2 {
        Vec2::new(self.x * k, self.y * k)
    }
}
impl Mul<Vec2> for f64 {
    type Output = Vec2;
    #[inline]
    fn mul(self, v: Vec2) -> Vec2 {
        Vec2::new(self * v.x, self * v.y)
    }
}
impl AddAssign for Vec2 {
    #[inline]
    fn add_assign(&mut self, o: Vec2) {
        self.x += o.x;
        self.y += o.y;
    }
}
impl SubAssign for Vec2 {
    #[inline]
    fn sub_assign(&mut self, o: Vec2) {
        self.x -= o.x;
        self.y -= o.y;
    }
}

// ---------------------------------------------------------------------------------------
// polygons
// ---------------------------------------------------------------------------------------

/// Largest vertex count per input polygon for which [`convex_overlap`] and
/// [`convex_overlap_summary`] work entirely in stack buffers; larger polygons are handled
/// by a heap-allocating path with the same results.
pub const MAX_STACK_VERTICES: usize = 16;

/// Overlap polygons with an area at or below this (m²) count as "no overlap".
pub const MIN_OVERLAP_AREA: f64 = 1e-12;

/// Signed area (positive for counter-clockwise vertex order) and area centroid of a simple
/// polygon.
///
/// The polygon is implicitly closed (last vertex connects to the first). For fewer than
/// three vertices, or a polygon whose area vanishes, the centroid is the vertex mean.
///
/// ```
/// use crashrecon_core::geometry::{polygon_area_centroid, Vec2};
/// let square = [Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), Vec2::new(2.0, 2.0), Vec2::new(0.0, 2.0)];
/// let (area, c) = polygon_area_centroid(&square);
/// assert_eq!(area, 4.0);
/// assert_eq!(c, Vec2::new(1.0, 1.0));
/// ```
pub fn polygon_area_centroid(poly: &[Vec2]) -> (f64, Vec2) {
    let n = poly.len();
    if n == 0 {
        return (0.0, Vec2::ZERO);
    }
    // shoelace sums about the first vertex (keeps round-off small far from the origin)
    let o = poly[0];
    let mut area2 = 0.0;
    let mut moment = Vec2::ZERO;
    let mut extent2: f64 = 0.0;
    let mut mean = Vec2::ZERO;
    for i in 0..n {
        let p = poly[i] - o;
        let q = poly[(i + 1) % n] - o;
        // w = p × q = twice the area of triangle (o, p, q)
        let w = p.cross(q);
        area2 += w;
        moment += (p + q) * w;
        extent2 = extent2.max(p.norm2());
        mean += p;
    }
    // degenerate (collinear or repeated) vertices: no meaningful area centroid
    if n < 3 || area2.is_nan() || area2.abs() <= 1e-14 * extent2 {
        return (0.5 * area2, o + mean * (1.0 / n as f64));
    }
    // c = Σ (p + q)(p × q) / (6 A) with 2A = area2
    (0.5 * area2, o + moment * (1.0 / (3.0 * area2)))
}

/// Whether `poly` is a strictly convex, non-degenerate polygon (either winding).
///
/// Requires at least three finite vertices, no repeated consecutive vertices, no three
/// consecutive collinear vertices, all turns in the same direction and exactly one full
/// turn in total (which rules out self-intersecting "star" polygons).
pub fn is_convex(poly: &[Vec2]) -> bool {
    let n = poly.len();
    if n < 3 || !poly.iter().all(|p| p.is_finite()) {
        return false;
    }
    let mut sign = 0.0;
    let mut turning = 0.0;
    for i in 0..n {
        let e1 = poly[(i + 1) % n] - poly[i];
        let e2 = poly[(i + 2) % n] - poly[(i + 1) % n];
        let scale = (e1.norm2() * e2.norm2()).sqrt();
        // repeated vertex
        if scale == 0.0 {
            return false;
        }
        // collinear vertices or a spike are not strictly convex
        let c = e1.cross(e2);
        if c.abs() <= 1e-12 * scale {
            return false;
        }
        // every turn in the same direction
        if sign == 0.0 {
            sign = c.signum();
        } else if c.signum() != sign {
            return false;
        }
        // exterior angle at vertex i + 1
        turning += c.atan2(e1.dot(e2));
    }
    // one full turn, not two or more (a pentagram turns twice)
    (turning.abs() - std::f64::consts::TAU).abs() < 1e-6
}

/// Reorder `poly` counter-clockwise (positive signed area) if it is clockwise; the first
/// vertex stays first. Takes any mutable slice, so `make_ccw(&mut vec)` works.
pub fn make_ccw(poly: &mut [Vec2]) {
    if polygon_area_centroid(poly).0 < 0.0 {
        // [v0, v1, …, vn-1] → [v0, vn-1, …, v1]
        poly.reverse();
        poly.rotate_right(1);
    }
}

/// Whether `p` lies inside the simple polygon `poly` (any winding, convex or not), by the
/// even-odd crossing rule. Points exactly on the boundary may fall either way.
pub fn point_in_polygon(p: Vec2, poly: &[Vec2]) -> bool {
    let n = poly.len();
    if n < 3 {
        return false;
    }
    // count crossings of the ray from p towards +x (half-open rule in y)
    let mut inside = false;
    let mut j = n - 1;
    for i in 0..n {
        let (pi, pj) = (poly[i], poly[j]);
        if (pi.y > p.y) != (pj.y > p.y) {
            // x of the edge at height p.y (pi.y ≠ pj.y here)
            let x = pj.x + (p.y - pj.y) * (pi.x - pj.x) / (pi.y - pj.y);
            if p.x < x {
                inside = !inside;
            }
        }
        j = i;
    }
    inside
}

/// Largest distance from `about` to a vertex of `poly` (0 for an empty polygon), m.
pub fn bounding_radius(poly: &[Vec2], about: Vec2) -> f64 {
    poly.iter()
        .map(|&p| (p - about).norm2())
        .fold(0.0, f64::max)
        .sqrt()
}

/// Whether the strictly convex polygons `a` and `b` (either winding) are strictly
/// separated by the supporting line of one of their edges (separating-axis theorem).
///
/// A cheap exact rejection before [`convex_overlap`]: when this returns `true` the
/// polygons are disjoint and `convex_overlap` would return `None`. Touching polygons
/// (zero gap) and non-finite vertices return `false`, leaving the decision to the full
/// overlap computation; a polygon of fewer than three vertices or with a degenerate first
/// turn contributes no separating edges of its own.
///
/// ```
/// use crashrecon_core::geometry::{convex_separated, Vec2};
/// let sq = |x: f64| [Vec2::new(x, 0.0), Vec2::new(x + 1.0, 0.0), Vec2::new(x + 1.0, 1.0), Vec2::new(x, 1.0)];
/// assert!(convex_separated(&sq(0.0), &sq(1.5)));
/// assert!(!convex_separated(&sq(0.0), &sq(0.5)));
/// ```
pub fn convex_separated(a: &[Vec2], b: &[Vec2]) -> bool {
    outside_an_edge_of(a, b) || outside_an_edge_of(b, a)
}

/// Whether every vertex of `q` lies strictly outside the supporting line of one edge of
/// the strictly convex polygon `p`.
///
/// For a convex `p` the edge is its extreme point set along the edge's outward normal, so
/// this is the separating-axis test on that normal; it needs no projection of `p` itself.
fn outside_an_edge_of(p: &[Vec2], q: &[Vec2]) -> bool {
    let n = p.len();
    if n < 3 {
        return false;
    }
    // winding from the first turn (all turns agree for a strictly convex polygon):
    // inside is to the left of each edge when counter-clockwise
    let turn = (p[1] - p[0]).cross(p[2] - p[1]);
    let outside_sign = if turn > 0.0 {
        -1.0
    } else if turn < 0.0 {
        1.0
    } else {
        // degenerate or NaN: no decision
        return false;
    };
    (0..n).any(|i| {
        let origin = p[i];
        let edge = p[(i + 1) % n] - origin;
        // side of q's vertex v: sign of edge × (v − origin); NaN counts as not outside
        q.iter().all(|&v| outside_sign * edge.cross(v - origin) > 0.0)
    })
}

/// Intersection of two convex polygons with its contact plane (see [`convex_overlap`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Overlap {
    /// Overlap polygon, counter-clockwise.
    pub polygon: Vec<Vec2>,
    /// Overlap area, m² (> [`MIN_OVERLAP_AREA`]).
    pub area: f64,
    /// Area centroid of the overlap, m.
    pub centroid: Vec2,
    /// Unit tangent of the contact plane; `plane_tangent.perp()` is the plane normal
    /// pointing from polygon `b` towards polygon `a`.
    pub plane_tangent: Vec2,
}

/// [`Overlap`] without the polygon: what [`convex_overlap_summary`] returns without
/// allocating.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OverlapSummary {
    /// Overlap area, m² (> [`MIN_OVERLAP_AREA`]).
    pub area: f64,
    /// Area centroid of the overlap, m.
    pub centroid: Vec2,
    /// Unit tangent of the contact plane; `plane_tangent.perp()` is the plane normal
    /// pointing from polygon `b` towards polygon `a`.
    pub plane_tangent: Vec2,
}

/// Intersection of two convex polygons `a` and `b` (counter-clockwise expected; a clockwise
/// input is tolerated) by Sutherland–Hodgman clipping of `a` against each edge of `b`.
///
/// Returns `None` when the polygons do not overlap, only touch (along an edge or at a
/// vertex), or the overlap area is at most [`MIN_OVERLAP_AREA`]; also for degenerate or
/// non-finite input.
///
/// **Contact plane rule.** Crossing points are the points where an edge of `a` meets an
/// edge of `b` (parallel edge pairs are skipped). The plane tangent is the direction of
/// the line through the two crossing points that lie farthest apart — for a corner of one
/// outline pushed into the side of the other, the line joining the two places where the
/// outlines cut each other. When there are fewer than two distinct crossing points (one
/// polygon inside the other) the tangent is the major principal axis of the overlap
/// polygon's central second area moment (the x-axis for an isotropic overlap such as a
/// square). The sign is chosen so that the normal `plane_tangent.perp()` points from the
/// centroid of `b` towards the centroid of `a` (when the centroids coincide the tangent has
/// x > 0, or y > 0 if x = 0).
///
/// Polygons with at most [`MAX_STACK_VERTICES`] vertices each are processed in stack
/// buffers; the only allocation is the returned polygon. Use [`convex_overlap_summary`] to
/// avoid that one too.
///
/// ```
/// use crashrecon_core::geometry::{convex_overlap, Vec2};
/// let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
///     vec![Vec2::new(x0, y0), Vec2::new(x1, y0), Vec2::new(x1, y1), Vec2::new(x0, y1)]
/// };
/// // front of a car (a) pushed 0.5 m into the side of another (b)
/// let o = convex_overlap(&rect(0.0, -1.0, 4.0, 1.0), &rect(3.5, -3.0, 5.5, 3.0)).unwrap();
/// assert!((o.area - 1.0).abs() < 1e-12);
/// assert!((o.plane_tangent - Vec2::new(0.0, 1.0)).norm() < 1e-12);
/// ```
pub fn convex_overlap(a: &[Vec2], b: &[Vec2]) -> Option<Overlap> {
    fn finish<B: PointBuf>(s: OverlapSummary, poly: &B) -> Overlap {
        Overlap {
            polygon: poly.as_slice().to_vec(),
            area: s.area,
            centroid: s.centroid,
            plane_tangent: s.plane_tangent,
        }
    }
    // fast path: fixed-size stack buffers
    if a.len() <= MAX_STACK_VERTICES && b.len() <= MAX_STACK_VERTICES {
        let mut bufs = StackBuffers::new();
        let (poly, tmp, cross) = bufs.split();
        if let Ok(res) = overlap_core(a, b, poly, tmp, cross) {
            return res.map(|s| finish(s, poly));
        }
    }
    // large or pathological input: growable buffers
    let (mut poly, mut tmp, mut cross) = (Vec::new(), Vec::new(), Vec::new());
    overlap_core(a, b, &mut poly, &mut tmp, &mut cross)
        .ok()
        .flatten()
        .map(|s| finish(s, &poly))
}

/// As [`convex_overlap`] but without the overlap polygon; allocation-free when both
/// polygons have at most [`MAX_STACK_VERTICES`] vertices.
pub fn convex_overlap_summary(a: &[Vec2], b: &[Vec2]) -> Option<OverlapSummary> {
    // fast path: fixed-size stack buffers
    if a.len() <= MAX_STACK_VERTICES && b.len() <= MAX_STACK_VERTICES {
        let mut bufs = StackBuffers::new();
        let (poly, tmp, cross) = bufs.split();
        if let Ok(res) = overlap_core(a, b, poly, tmp, cross) {
            return res;
        }
    }
    // large or pathological input: growable buffers
    let (mut poly, mut tmp, mut cross) = (Vec::new(), Vec::new(), Vec::new());
    overlap_core(a, b, &mut poly, &mut tmp, &mut cross)
        .ok()
        .flatten()
}

/// The extent of the overlap polygon of `a` and `b` along the unit direction `d` from
/// `origin`: (min, max) of (p − origin)·d over its vertices, or `None` where they do not
/// overlap. The same polygon as [`convex_overlap`], allocation-free when both polygons have
/// at most [`MAX_STACK_VERTICES`] vertices (sustained contact asks it every step).
pub fn convex_overlap_extent(a: &[Vec2], b: &[Vec2], origin: Vec2, d: Vec2) -> Option<(f64, f64)> {
    fn extent(poly: &[Vec2], origin: Vec2, d: Vec2) -> (f64, f64) {
        let key = |p: &Vec2| (*p - origin).dot(d);
        let lo = poly.iter().map(key).fold(f64::INFINITY, f64::min);
        let hi = poly.iter().map(key).fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }
    if a.len() <= MAX_STACK_VERTICES && b.len() <= MAX_STACK_VERTICES {
        let mut bufs = StackBuffers::new();
        let (poly, tmp, cross) = bufs.split();
        if let Ok(res) = overlap_core(a, b, poly, tmp, cross) {
            return res.map(|_| extent(poly.as_slice(), origin, d));
        }
    }
    let (mut poly, mut tmp, mut cross) = (Vec::new(), Vec::new(), Vec::new());
    overlap_core(a, b, &mut poly, &mut tmp, &mut cross)
        .ok()
        .flatten()
        .map(|_| extent(&poly, origin, d))
}

/// A fixed-capacity buffer ran full.
/// One edge of one of two polygons: `of_b` says which polygon, `edge` is the index of its
/// first vertex (the edge runs from vertex `edge` to vertex `edge + 1`, cyclically).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Face {
    /// `false`: an edge of polygon `a`; `true`: an edge of polygon `b`.
    pub of_b: bool,
    /// Index of the edge's first vertex.
    pub edge: usize,
}

impl Face {
    /// Unit direction of this face in the polygons `a`, `b` (from its first vertex to its
    /// second); `None` for an index out of range or a zero-length edge.
    pub fn direction(self, a: &[Vec2], b: &[Vec2]) -> Option<Vec2> {
        let (p, q) = self.endpoints(a, b)?;
        let d = q - p;
        let len = d.norm();
        (len > 0.0 && len.is_finite()).then(|| d * (1.0 / len))
    }

    /// First and second vertex of this face in the polygons `a`, `b`.
    pub fn endpoints(self, a: &[Vec2], b: &[Vec2]) -> Option<(Vec2, Vec2)> {
        let poly = if self.of_b { b } else { a };
        let n = poly.len();
        (self.edge < n && n >= 3).then(|| (poly[self.edge], poly[(self.edge + 1) % n]))
    }

    /// The point of this face's supporting line nearest to `p`.
    pub fn project(self, a: &[Vec2], b: &[Vec2], p: Vec2) -> Option<Vec2> {
        let (q0, _) = self.endpoints(a, b)?;
        let d = self.direction(a, b)?;
        Some(q0 + d * (p - q0).dot(d))
    }
}

/// The struck face of two overlapping strictly convex, counter-clockwise polygons: the edge
/// (of either polygon) along whose outward normal the two overlap least, with that overlap
/// (m) — the separating-axis theorem's axis of least penetration.
///
/// For an edge of polygon P with outward unit normal n̂ and a vertex p₀ on it, the overlap of
/// the other polygon Q along n̂ is p₀·n̂ − min_q q·n̂ (P's extreme along n̂ is that edge).
/// Taken at first contact, when the penetration is at most one step of travel, this is the
/// face the other body ran into: the rear of a car struck from behind, the side of a car
/// struck broadside, the face of a wall. Ties (within 1e-9 m, e.g. the parallel bumpers of
/// an inline crash) go to the edge of `b`, the other outline. `None` for degenerate input.
///
/// ```
/// use crashrecon_core::geometry::{least_penetration_face, Face, Vec2};
/// let rect = |x0: f64, y0: f64, x1: f64, y1: f64| {
///     vec![Vec2::new(x0, y0), Vec2::new(x1, y0), Vec2::new(x1, y1), Vec2::new(x0, y1)]
/// };
/// // the front of a (x = 4) 0.05 m into the left side (x = 3.95) of b
/// let (face, depth) = least_penetration_face(&rect(0.0, -1.0, 4.0, 1.0), &rect(3.95, -3.0, 5.95, 3.0)).unwrap();
/// assert_eq!(face, Face { of_b: true, edge: 3 });
/// assert!((depth - 0.05).abs() < 1e-12);
/// ```
pub fn least_penetration_face(a: &[Vec2], b: &[Vec2]) -> Option<(Face, f64)> {
    if a.len() < 3 || b.len() < 3 {
        return None;
    }
    let mut best: Option<(Face, f64)> = None;
    for (of_b, p, q) in [(true, b, a), (false, a, b)] {
        let n = p.len();
        for i in 0..n {
            let p0 = p[i];
            let d = p[(i + 1) % n] - p0;
            let len = d.norm();
            if !(len > 0.0 && len.is_finite()) {
                continue;
            }
            // outward normal of a counter-clockwise edge: the edge turned −90°
            let normal = Vec2::new(d.y, -d.x) * (1.0 / len);
            // overlap along n̂ = p₀·n̂ − min_q q·n̂
            let reach = p0.dot(normal);
            let depth = q.iter().map(|&v| reach - v.dot(normal)).fold(f64::NEG_INFINITY, f64::max);
            if !depth.is_finite() {
                continue;
            }
            if best.is_none_or(|(_, d0)| depth < d0 - 1e-9) {
                best = Some((Face { of_b, edge: i }, depth));
            }
        }
    }
    best
}

#[derive(Debug)]
struct Overflow;

/// Minimal point-list interface shared by stack buffers and `Vec`.
trait PointBuf {
    fn clear(&mut self);
    fn push(&mut self, p: Vec2) -> Result<(), Overflow>;
    fn as_slice(&self) -> &[Vec2];
    fn as_mut_slice(&mut self) -> &mut [Vec2];
}

impl PointBuf for Vec<Vec2> {
    fn clear(&mut self) {
        Vec::clear(self)
    }
    fn push(&mut self, p: Vec2) -> Result<(), Overflow> {
        Vec::push(self, p);
        Ok(())
    }
    fn as_slice(&self) -> &[Vec2] {
        self
    }
    fn as_mut_slice(&mut self) -> &mut [Vec2] {
        self
    }
}

/// Capacity of each stack buffer. Clipping two convex polygons of ≤ 16 vertices gives at
/// most 32 vertices and generically at most 32 boundary crossings; the margin covers
/// duplicates from vertices lying on edges. Overflow switches to the `Vec` path.
const STACK_CAP: usize = 4 * MAX_STACK_VERTICES;

struct StackBuf {
    pts: [Vec2; STACK_CAP],
    len: usize,
}

impl PointBuf for StackBuf {
    fn clear(&mut self) {
        self.len = 0;
    }
    fn push(&mut self, p: Vec2) -> Result<(), Overflow> {
        if self.len == STACK_CAP {
            return Err(Overflow);
        }
        self.pts[self.len] = p;
        self.len += 1;
        Ok(())
    }
    fn as_slice(&self) -> &[Vec2] {
        &self.pts[..self.len]
    }
    fn as_mut_slice(&mut self) -> &mut [Vec2] {
        &mut self.pts[..self.len]
    }
}

/// The three buffers of one overlap computation.
struct StackBuffers([StackBuf; 3]);

impl StackBuffers {
    fn new() -> Self {
        let empty = || StackBuf {
            pts: [Vec2::ZERO; STACK_CAP],
            len: 0,
        };
        StackBuffers([empty(), empty(), empty()])
    }
    fn split(&mut self) -> (&mut StackBuf, &mut StackBuf, &mut StackBuf) {
        let [p, t, c] = &mut self.0;
        (p, t, c)
    }
}

/// Overlap of `a` and `b`; leaves the CCW overlap polygon in `poly`.
fn overlap_core<B: PointBuf>(
    a: &[Vec2],
    b: &[Vec2],
    poly: &mut B,
    tmp: &mut B,
    cross: &mut B,
) -> Result<Option<OverlapSummary>, Overflow> {
    if a.len() < 3 || b.len() < 3 {
        return Ok(None);
    }
    // winding of the clip polygon sets which side of its edges is inside
    let (area_a, centroid_a) = polygon_area_centroid(a);
    let (area_b, centroid_b) = polygon_area_centroid(b);
    if area_a.is_nan() || area_b.is_nan() || area_a.abs().min(area_b.abs()) <= MIN_OVERLAP_AREA {
        return Ok(None);
    }
    let orient = area_b.signum();

    // clip a against every edge of b
    clip_convex(a, b, orient, poly, tmp)?;
    let (mut area, centroid) = polygon_area_centroid(poly.as_slice());
    if area < 0.0 {
        // clockwise subject gives a clockwise result
        poly.as_mut_slice().reverse();
        area = -area;
    }
    if area.is_nan() || area <= MIN_OVERLAP_AREA || !centroid.is_finite() {
        return Ok(None);
    }

    // contact plane: line through the farthest-apart boundary crossings
    boundary_crossings(a, b, cross)?;
    let pts = cross.as_slice();
    let mut best = (0.0, Vec2::ZERO);
    for i in 0..pts.len() {
        for j in i + 1..pts.len() {
            let d = pts[j] - pts[i];
            if d.norm2() > best.0 {
                best = (d.norm2(), d);
            }
        }
    }
    // distinct crossings are farther apart than round-off at the overlap's size
    let mut tangent = if best.0 > 1e-18 * area {
        best.1 * (1.0 / best.0.sqrt())
    } else {
        // contained polygon: major principal axis of the overlap
        major_principal_axis(poly.as_slice(), centroid)
    };

    // sign: canonical first, then the normal tangent.perp() points from b towards a
    if tangent.x < 0.0 || (tangent.x == 0.0 && tangent.y < 0.0) {
        tangent = -tangent;
    }
    if tangent.perp().dot(centroid_a - centroid_b) < 0.0 {
        tangent = -tangent;
    }
    if !tangent.is_finite() {
        return Ok(None);
    }
    Ok(Some(OverlapSummary {
        area,
        centroid,
        plane_tangent: tangent,
    }))
}

/// Sutherland–Hodgman: clip `subject` by each edge of the convex `clip`
/// (`orient` = +1 for CCW `clip`, −1 for CW). The result ends in `out`.
fn clip_convex<B: PointBuf>(
    subject: &[Vec2],
    clip: &[Vec2],
    orient: f64,
    out: &mut B,
    tmp: &mut B,
) -> Result<(), Overflow> {
    out.clear();
    for &p in subject {
        out.push(p)?;
    }
    let m = clip.len();
    let mut cur = out;
    let mut next = tmp;
    let mut swapped = false;
    for j in 0..m {
        let c0 = clip[j];
        let edge = clip[(j + 1) % m] - c0;
        next.clear();
        let src = cur.as_slice();
        let k = src.len();
        if k == 0 {
            break;
        }
        // walk the subject edges (s → e), keeping the inside part
        for i in 0..k {
            let s = src[(i + k - 1) % k];
            let e = src[i];
            // signed side: ≥ 0 inside (left of a CCW edge)
            let ds = orient * edge.cross(s - c0);
            let de = orient * edge.cross(e - c0);
            if de >= 0.0 {
                if ds < 0.0 {
                    // entering: x = s + (e − s) ds / (ds − de)
                    next.push(s + (e - s) * (ds / (ds - de)))?;
                }
                next.push(e)?;
            } else if ds >= 0.0 {
                // leaving
                next.push(s + (e - s) * (ds / (ds - de)))?;
            }
        }
        std::mem::swap(&mut cur, &mut next);
        swapped = !swapped;
    }
    // after an odd number of swaps the result sits in `tmp`: copy it back
    if swapped {
        next.clear();
        for &p in cur.as_slice() {
            next.push(p)?;
        }
    }
    Ok(())
}

/// Points where an edge of `a` meets an edge of `b` (closed segments; parallel pairs skipped).
fn boundary_crossings<B: PointBuf>(a: &[Vec2], b: &[Vec2], out: &mut B) -> Result<(), Overflow> {
    out.clear();
    let (n, m) = (a.len(), b.len());
    for i in 0..n {
        let p = a[i];
        let r = a[(i + 1) % n] - p;
        for j in 0..m {
            let q = b[j];
            let s = b[(j + 1) % m] - q;
            // p + t r = q + u s  ⇒  t = (q − p) × s / (r × s),  u = (q − p) × r / (r × s)
            let den = r.cross(s);
            if den * den <= 1e-24 * r.norm2() * s.norm2() {
                continue;
            }
            let qp = q - p;
            let t = qp.cross(s) / den;
            let u = qp.cross(r) / den;
            if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
                out.push(p + r * t)?;
            }
        }
    }
    Ok(())
}

/// Unit direction of the major principal axis of the central second area moment of the
/// CCW polygon `poly` with centroid `c`.
fn major_principal_axis(poly: &[Vec2], c: Vec2) -> Vec2 {
    let n = poly.len();
    let (mut sxx, mut syy, mut sxy) = (0.0, 0.0, 0.0);
    for i in 0..n {
        let p = poly[i] - c;
        let q = poly[(i + 1) % n] - c;
        let w = p.cross(q);
        // ∫x² dA = Σ w (px² + px qx + qx²) / 12, likewise y
        sxx += w * (p.x * p.x + p.x * q.x + q.x * q.x);
        syy += w * (p.y * p.y + p.y * q.y + q.y * q.y);
        // ∫xy dA = Σ w (px qy + 2 px py + 2 qx qy + qx py) / 24
        sxy += w * (p.x * q.y + 2.0 * p.x * p.y + 2.0 * q.x * q.y + q.x * p.y);
    }
    let (jxx, jyy, jxy) = (sxx / 12.0, syy / 12.0, sxy / 24.0);
    // largest eigenvector of [[jxx, jxy], [jxy, jyy]]: tan 2θ = 2 jxy / (jxx − jyy)
    Vec2::from_angle(0.5 * (2.0 * jxy).atan2(jxx - jyy))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    /// Axis-aligned rectangle, CCW.
    fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<Vec2> {
        vec![v(x0, y0), v(x1, y0), v(x1, y1), v(x0, y1)]
    }

    /// Rotate by `angle` about the origin, then translate by `shift`.
    fn transform(poly: &[Vec2], angle: f64, shift: Vec2) -> Vec<Vec2> {
        let (s, c) = angle.sin_cos();
        poly.iter().map(|p| p.rotate_sc(s, c) + shift).collect()
    }

    fn close(a: Vec2, b: Vec2, tol: f64) -> bool {
        (a - b).norm() <= tol
    }

    #[test]
    fn square_area_and_centroid() {
        let sq = rect(1.0, 2.0, 4.0, 5.0);
        let (area, c) = polygon_area_centroid(&sq);
        assert_eq!(area, 9.0);
        assert!(close(c, v(2.5, 3.5), 1e-15));
        // clockwise order gives the negative area and the same centroid
        let cw: Vec<_> = sq.iter().rev().copied().collect();
        let (area_cw, c_cw) = polygon_area_centroid(&cw);
        assert_eq!(area_cw, -9.0);
        assert!(close(c_cw, c, 1e-15));
    }

    #[test]
    fn triangle_area_and_centroid_far_from_origin() {
        let o = v(1e6, -2e6);
        let tri = [o + v(0.0, 0.0), o + v(3.0, 0.0), o + v(0.0, 6.0)];
        let (area, c) = polygon_area_centroid(&tri);
        assert!((area - 9.0).abs() < 1e-9);
        // centroid of a triangle = mean of its vertices
        assert!(close(c, o + v(1.0, 2.0), 1e-9));
    }

    #[test]
    fn degenerate_polygon_area_is_zero_centroid_is_vertex_mean() {
        let line = [v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)];
        let (area, c) = polygon_area_centroid(&line);
        assert_eq!(area, 0.0);
        assert!(close(c, v(1.0, 0.0), 1e-15));
        assert_eq!(polygon_area_centroid(&[]), (0.0, Vec2::ZERO));
    }

    #[test]
    fn convexity() {
        let sq = rect(0.0, 0.0, 1.0, 1.0);
        assert!(is_convex(&sq));
        let cw: Vec<_> = sq.iter().rev().copied().collect();
        assert!(is_convex(&cw));
        assert!(is_convex(&[v(0.0, 0.0), v(1.0, 0.0), v(0.0, 1.0)]));
        // concave "arrow"
        assert!(!is_convex(&[
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(1.0, 0.5),
            v(2.0, 2.0),
            v(0.0, 2.0)
        ]));
        // collinear vertex, repeated vertex, too few vertices, non-finite
        assert!(!is_convex(&[
            v(0.0, 0.0),
            v(1.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 1.0)
        ]));
        assert!(!is_convex(&[
            v(0.0, 0.0),
            v(1.0, 0.0),
            v(1.0, 0.0),
            v(0.0, 1.0)
        ]));
        assert!(!is_convex(&[v(0.0, 0.0), v(1.0, 0.0)]));
        assert!(!is_convex(&[v(0.0, 0.0), v(f64::NAN, 0.0), v(0.0, 1.0)]));
        // pentagram: every turn the same way, but two full turns
        let star: Vec<_> = (0..5)
            .map(|k| Vec2::from_angle(k as f64 * 2.0 * std::f64::consts::TAU / 5.0))
            .collect();
        assert!(!is_convex(&star));
        // regular 16-gon
        let ngon: Vec<_> = (0..16)
            .map(|k| Vec2::from_angle(k as f64 * std::f64::consts::TAU / 16.0))
            .collect();
        assert!(is_convex(&ngon));
    }

    #[test]
    fn make_ccw_reverses_clockwise_and_keeps_first_vertex() {
        let mut p = vec![v(0.0, 0.0), v(0.0, 1.0), v(1.0, 1.0), v(1.0, 0.0)];
        make_ccw(&mut p);
        assert_eq!(p, rect(0.0, 0.0, 1.0, 1.0));
        let before = p.clone();
        make_ccw(&mut p);
        assert_eq!(p, before);
    }

    #[test]
    fn point_in_polygon_even_odd() {
        // concave "U": the notch is outside
        let u = [
            v(0.0, 0.0),
            v(3.0, 0.0),
            v(3.0, 3.0),
            v(2.0, 3.0),
            v(2.0, 1.0),
            v(1.0, 1.0),
            v(1.0, 3.0),
            v(0.0, 3.0),
        ];
        assert!(point_in_polygon(v(0.5, 2.0), &u));
        assert!(point_in_polygon(v(1.5, 0.5), &u));
        assert!(!point_in_polygon(v(1.5, 2.0), &u));
        assert!(!point_in_polygon(v(-1.0, 0.5), &u));
        assert!(!point_in_polygon(v(4.0, 0.5), &u));
        // winding does not matter
        let rev: Vec<_> = u.iter().rev().copied().collect();
        assert!(point_in_polygon(v(0.5, 2.0), &rev));
        assert!(!point_in_polygon(v(1.5, 2.0), &rev));
        // ray through a vertex at the same height is counted once
        let diamond = [v(0.0, -1.0), v(1.0, 0.0), v(0.0, 1.0), v(-1.0, 0.0)];
        assert!(point_in_polygon(v(0.0, 0.0), &diamond));
        assert!(!point_in_polygon(v(-2.0, 0.0), &diamond));
    }

    #[test]
    fn bounding_radius_is_farthest_vertex() {
        let sq = rect(-1.0, -1.0, 1.0, 1.0);
        assert!((bounding_radius(&sq, Vec2::ZERO) - 2f64.sqrt()).abs() < 1e-15);
        assert!((bounding_radius(&sq, v(1.0, 1.0)) - 8f64.sqrt()).abs() < 1e-15);
        assert_eq!(bounding_radius(&[], Vec2::ZERO), 0.0);
    }

    #[test]
    fn overlap_of_axis_aligned_rectangles_front_into_side() {
        // front of a (2 m wide) 0.5 m into the side of b
        let a = rect(0.0, -1.0, 4.0, 1.0);
        let b = rect(3.5, -3.0, 5.5, 3.0);
        let o = convex_overlap(&a, &b).unwrap();
        assert!((o.area - 1.0).abs() < 1e-14);
        assert!(close(o.centroid, v(3.75, 0.0), 1e-14));
        // the outlines cross at (3.5, ±1): plane along y, normal from b towards a is −x
        assert!(close(o.plane_tangent, v(0.0, 1.0), 1e-14));
        assert!(close(o.plane_tangent.perp(), v(-1.0, 0.0), 1e-14));
        assert_eq!(o.polygon.len(), 4);
        assert!(polygon_area_centroid(&o.polygon).0 > 0.0);
        // swapping the roles flips the normal only
        let o2 = convex_overlap(&b, &a).unwrap();
        assert!((o2.area - o.area).abs() < 1e-14);
        assert!(close(o2.centroid, o.centroid, 1e-14));
        assert!(close(o2.plane_tangent, -o.plane_tangent, 1e-14));
    }

    #[test]
    fn overlap_of_axis_aligned_rectangles_corner_into_corner() {
        let a = rect(0.0, 0.0, 2.0, 1.0);
        let b = rect(1.0, 0.5, 3.0, 1.5);
        let o = convex_overlap(&a, &b).unwrap();
        assert!((o.area - 0.5).abs() < 1e-14);
        assert!(close(o.centroid, v(1.5, 0.75), 1e-14));
        // crossings at (2, 0.5) and (1, 1): the overlap's diagonal
        let d = v(-1.0, 0.5) * (1.0 / 1.25f64.sqrt());
        assert!(close(o.plane_tangent, d, 1e-14) || close(o.plane_tangent, -d, 1e-14));
        // normal points from b (centroid (2, 1)) towards a (centroid (1, 0.5))
        assert!(o.plane_tangent.perp().dot(v(-1.0, -0.5)) > 0.0);
    }

    #[test]
    fn rotated_and_translated_overlap_transforms_with_the_pair() {
        let a = rect(0.0, -1.0, 4.0, 1.0);
        let b = rect(3.5, -3.0, 5.5, 3.0);
        for k in 0..24 {
            let angle = k as f64 * 0.2618 + 0.1;
            let shift = v(100.0 * angle.cos(), -37.0 + k as f64);
            let (s, c) = angle.sin_cos();
            let o =
                convex_overlap(&transform(&a, angle, shift), &transform(&b, angle, shift)).unwrap();
            assert!((o.area - 1.0).abs() < 1e-11, "k={k} area={}", o.area);
            assert!(close(
                o.centroid,
                v(3.75, 0.0).rotate_sc(s, c) + shift,
                1e-11
            ));
            assert!(close(o.plane_tangent, v(0.0, 1.0).rotate_sc(s, c), 1e-11));
        }
    }

    #[test]
    fn rotated_square_over_square_gives_octagon() {
        // unit-half-width square and the same rotated by 45°: regular octagon
        let a = rect(-1.0, -1.0, 1.0, 1.0);
        let b = transform(&a, std::f64::consts::FRAC_PI_4, Vec2::ZERO);
        let o = convex_overlap(&a, &b).unwrap();
        // octagon with inradius 1: area = 8 tan(π/8)
        let expected = 8.0 * (std::f64::consts::PI / 8.0).tan();
        assert!((o.area - expected).abs() < 1e-13);
        assert!(close(o.centroid, Vec2::ZERO, 1e-14));
        assert_eq!(o.polygon.len(), 8);
        assert!((o.plane_tangent.norm() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn contained_polygon_uses_major_principal_axis() {
        // 2 m × 0.5 m rectangle at 30° well inside a big square
        let small = transform(
            &rect(-1.0, -0.25, 1.0, 0.25),
            30f64.to_radians(),
            v(0.3, -0.2),
        );
        let big = rect(-5.0, -5.0, 5.0, 5.0);
        let axis = Vec2::from_angle(30f64.to_radians());
        for (a, b) in [(&small, &big), (&big, &small)] {
            let o = convex_overlap(a, b).unwrap();
            assert!((o.area - 1.0).abs() < 1e-13);
            assert!(close(o.centroid, v(0.3, -0.2), 1e-13));
            assert!(close(o.plane_tangent, axis, 1e-12) || close(o.plane_tangent, -axis, 1e-12));
        }
        // identical squares: isotropic overlap, tangent along x by convention
        let sq = rect(0.0, 0.0, 1.0, 1.0);
        let o = convex_overlap(&sq, &sq).unwrap();
        assert!((o.area - 1.0).abs() < 1e-14);
        assert!((o.plane_tangent.norm() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn least_penetration_face_is_the_face_run_into() {
        // rear-end: the front of a 3 cm into the rear of b (parallel faces tie: b's rear)
        let a = rect(0.0, -0.9, 4.5, 0.9);
        let b = rect(4.47, -0.4, 8.97, 1.4);
        let (face, depth) = least_penetration_face(&a, &b).unwrap();
        assert_eq!(face, Face { of_b: true, edge: 3 });
        assert!((depth - 0.03).abs() < 1e-12);
        assert!(close(face.direction(&a, &b).unwrap(), v(0.0, -1.0), 1e-15));
        // small overlap: a's front left quarter 4 cm into a wall face, not the wall's end
        let wall = rect(4.46, 0.45, 6.0, 20.0);
        let (face, depth) = least_penetration_face(&a, &wall).unwrap();
        assert_eq!(face, Face { of_b: true, edge: 3 });
        assert!((depth - 0.04).abs() < 1e-12);
        // the same face deep in (0.9 m) is still followed: its line and the projection
        let deep = rect(3.6, 0.45, 6.0, 20.0);
        let p = face.project(&a, &deep, v(4.05, 0.675)).unwrap();
        assert!(close(p, v(3.6, 0.675), 1e-12));
        // a corner of b into the side of a: a's edge
        let diamond = transform(&rect(-0.5, -0.5, 0.5, 0.5), std::f64::consts::FRAC_PI_4, v(2.0, 1.6));
        let (face, _) = least_penetration_face(&a, &diamond).unwrap();
        assert_eq!(face, Face { of_b: false, edge: 2 });
        assert!(least_penetration_face(&a, &[v(0.0, 0.0), v(1.0, 0.0)]).is_none());
    }

    #[test]
    fn disjoint_polygons_do_not_overlap() {
        assert!(convex_overlap(&rect(0.0, 0.0, 1.0, 1.0), &rect(2.0, 0.0, 3.0, 1.0)).is_none());
        // bounding boxes overlap, triangles do not
        let t1 = [v(0.0, 0.0), v(2.0, 0.0), v(0.0, 2.0)];
        let t2 = [v(2.0, 2.0), v(1.2, 2.0), v(2.0, 1.2)];
        assert!(convex_overlap(&t1, &t2).is_none());
        assert!(convex_overlap_summary(&t1, &t2).is_none());
    }

    #[test]
    fn touching_polygons_do_not_overlap() {
        // shared edge
        assert!(convex_overlap(&rect(0.0, 0.0, 1.0, 1.0), &rect(1.0, 0.0, 2.0, 1.0)).is_none());
        // shared vertex
        assert!(convex_overlap(&rect(0.0, 0.0, 1.0, 1.0), &rect(1.0, 1.0, 2.0, 2.0)).is_none());
        // degenerate input
        assert!(convex_overlap(&[v(0.0, 0.0), v(1.0, 0.0)], &rect(0.0, 0.0, 1.0, 1.0)).is_none());
        assert!(convex_overlap(
            &[v(0.0, 0.0), v(1.0, 0.0), v(2.0, 0.0)],
            &rect(0.0, -1.0, 3.0, 1.0)
        )
        .is_none());
    }

    #[test]
    fn clockwise_input_is_tolerated() {
        let a = rect(0.0, -1.0, 4.0, 1.0);
        let b = rect(3.5, -3.0, 5.5, 3.0);
        let rev = |p: &[Vec2]| p.iter().rev().copied().collect::<Vec<_>>();
        let ref_o = convex_overlap(&a, &b).unwrap();
        for (pa, pb) in [
            (rev(&a), b.clone()),
            (a.clone(), rev(&b)),
            (rev(&a), rev(&b)),
        ] {
            let o = convex_overlap(&pa, &pb).unwrap();
            assert!((o.area - ref_o.area).abs() < 1e-14);
            assert!(close(o.centroid, ref_o.centroid, 1e-14));
            assert!(close(o.plane_tangent, ref_o.plane_tangent, 1e-14));
            assert!(polygon_area_centroid(&o.polygon).0 > 0.0);
        }
    }

    #[test]
    fn summary_matches_full_overlap_and_large_polygons_use_heap_path() {
        // 40-gon (heap path) against a 16-gon (stack path limit)
        let circle = |n: usize, r: f64, c: Vec2| -> Vec<Vec2> {
            (0..n)
                .map(|k| c + Vec2::from_angle(k as f64 * std::f64::consts::TAU / n as f64) * r)
                .collect()
        };
        let big = circle(40, 2.0, Vec2::ZERO);
        let small = circle(16, 1.0, v(2.2, 0.3));
        let o = convex_overlap(&big, &small).unwrap();
        let s = convex_overlap_summary(&big, &small).unwrap();
        assert_eq!(
            (o.area, o.centroid, o.plane_tangent),
            (s.area, s.centroid, s.plane_tangent)
        );
        assert!(o.area > 0.0 && o.area < std::f64::consts::PI);
        let (area, c) = polygon_area_centroid(&o.polygon);
        assert!((area - o.area).abs() < 1e-12 && close(c, o.centroid, 1e-12));
        // normal roughly from small towards big, i.e. along −x
        assert!(o.plane_tangent.perp().x < -0.9);
        // stack path result equals heap path result
        let sq = rect(0.0, 0.0, 1.0, 1.0);
        let tri = [v(0.5, 0.5), v(2.0, 0.2), v(1.5, 1.5)];
        let fast = convex_overlap(&sq, &tri).unwrap();
        let (mut p, mut t, mut x) = (Vec::new(), Vec::new(), Vec::new());
        let slow = overlap_core(&sq, &tri, &mut p, &mut t, &mut x)
            .unwrap()
            .unwrap();
        assert_eq!(
            (fast.area, fast.centroid, fast.plane_tangent),
            (slow.area, slow.centroid, slow.plane_tangent)
        );
        assert_eq!(fast.polygon, p);
    }

    #[test]
    fn overlap_area_never_exceeds_either_polygon() {
        // sweep a rotated rectangle across another
        let a = rect(-2.0, -0.9, 2.0, 0.9);
        let b0 = rect(-2.3, -0.95, 2.3, 0.95);
        for k in 0..200 {
            let angle = k as f64 * 0.0731;
            let shift = v(-6.0 + k as f64 * 0.06, 0.5 * (k as f64 * 0.1).sin());
            let b = transform(&b0, angle, shift);
            if let Some(o) = convex_overlap(&a, &b) {
                assert!(o.area <= 4.0 * 1.8 + 1e-12);
                assert!(o.area > MIN_OVERLAP_AREA);
                assert!(o.centroid.is_finite() && (o.plane_tangent.norm() - 1.0).abs() < 1e-12);
                assert!(point_in_polygon(o.centroid, &a) && point_in_polygon(o.centroid, &b));
            }
        }
    }

    #[test]
    fn separating_axis_test_separates_apart_and_keeps_touching_polygons() {
        let a = rect(0.0, 0.0, 1.0, 1.0);
        // apart along x, along y, and diagonally (only an edge normal of the rotated one
        // separates)
        assert!(convex_separated(&a, &rect(1.1, 0.0, 2.0, 1.0)));
        assert!(convex_separated(&a, &rect(0.0, -2.0, 1.0, -0.1)));
        let diamond = transform(&rect(-0.5, -0.5, 0.5, 0.5), std::f64::consts::FRAC_PI_4, v(1.8, 1.8));
        assert!(convex_separated(&a, &diamond));
        // touching along an edge or at a vertex: left to the overlap computation
        assert!(!convex_separated(&a, &rect(1.0, 0.0, 2.0, 1.0)));
        assert!(!convex_separated(&a, &rect(1.0, 1.0, 2.0, 2.0)));
        // overlapping, either winding
        let cw: Vec<_> = rect(0.5, 0.5, 2.0, 2.0).iter().rev().copied().collect();
        assert!(!convex_separated(&a, &cw) && !convex_separated(&cw, &a));
        // a non-finite vertex is never called separated
        assert!(!convex_separated(&a, &[v(f64::NAN, 5.0), v(6.0, 5.0), v(6.0, 6.0)]));
    }

    /// A convex polygon: `n` points on an ellipse, rotated and shifted.
    fn ellipse_polygon(n: usize, semi: (f64, f64), angle: f64, shift: Vec2) -> Vec<Vec2> {
        let pts: Vec<_> = (0..n)
            .map(|k| {
                let t = k as f64 * std::f64::consts::TAU / n as f64;
                v(semi.0 * t.cos(), semi.1 * t.sin())
            })
            .collect();
        transform(&pts, angle, shift)
    }

    proptest::proptest! {
        #![proptest_config(proptest::test_runner::Config::with_cases(2000))]

        /// The separating-axis reject agrees with the clipping overlap: separated polygons
        /// never overlap, and polygons apart by more than round-off are always separated.
        #[test]
        fn separated_polygons_never_overlap(
            n in 3usize..20, m in 3usize..20,
            sa in (0.2..3.0f64, 0.2..3.0f64), sb in (0.2..3.0f64, 0.2..3.0f64),
            angle_a in 0.0..std::f64::consts::TAU, angle_b in 0.0..std::f64::consts::TAU,
            bx in -6.0..6.0f64, by in -6.0..6.0f64,
        ) {
            let a = ellipse_polygon(n, sa, angle_a, Vec2::ZERO);
            let b = ellipse_polygon(m, sb, angle_b, v(bx, by));
            let overlap = convex_overlap(&a, &b);
            if convex_separated(&a, &b) {
                proptest::prop_assert!(overlap.is_none());
            } else {
                // not separated: the polygons meet, so some vertex of one lies in (or on)
                // the other or an edge pair crosses; an overlap, or a touching contact
                let meet = a.iter().any(|p| point_in_polygon(*p, &b))
                    || b.iter().any(|p| point_in_polygon(*p, &a))
                    || {
                        let mut cross: Vec<Vec2> = Vec::new();
                        boundary_crossings(&a, &b, &mut cross).unwrap();
                        !cross.is_empty()
                    };
                proptest::prop_assert!(meet);
            }
        }
    }
}
