//! The terrain under 3D vehicles: its height and unit normal at a world point.
//!
//! Two kinds (`spec::TerrainSpec`):
//! - the **road plane** (no `terrain` in the spec): the plane through the origin with the
//!   road's grade. With the in-plane gravity g_road = g sinθ d̂ of `model::Road` (d̂ the
//!   downhill direction), the plane is z = −tanθ (d̂·p) and its unit normal
//!   n = (g_road / g, cosθ);
//! - a **regular height grid**: heights h_ij at (x₀ + i Δx, y₀ + j Δy), bilinear inside each
//!   cell, h = Σ h_corner · weight, with the normal from the bilinear gradient,
//!   n = (−∂h/∂x, −∂h/∂y, 1) / |…|. Outside the grid the height of the nearest edge holds
//!   (the terrain continues flat outwards), so a vehicle that leaves the grid never falls.
//!
//! The bilinear surface is continuous with a gradient that jumps across cell edges: a kerb
//! is a one-cell ramp whose steepness is its height over the cell size. Triangle meshes and
//! point clouds are resampled onto a grid at the case-file edge (`python/crashrecon`).

use crate::body3d::Vec3;
use crate::error::ModelError;
use crate::geometry::Vec2;
use crate::spec::{HeightGridSpec, TerrainSpec};
use crate::G;

/// Most nodes of a height grid (per side).
pub const MAX_GRID_NODES_PER_SIDE: usize = 4096;

/// The terrain's height and normal at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TerrainPoint {
    /// Height z, m.
    pub height: f64,
    /// Unit upward normal.
    pub normal: Vec3,
}

/// A validated regular height grid.
#[derive(Debug, Clone, PartialEq)]
pub struct HeightGrid {
    origin: Vec2,
    spacing: Vec2,
    nx: usize,
    ny: usize,
    /// Row-major along X: `heights[j * nx + i]`.
    heights: Vec<f64>,
}

/// The terrain of a model.
#[derive(Debug, Clone, PartialEq)]
pub enum Terrain {
    /// The road plane through the origin with unit normal `normal`.
    Plane {
        /// Unit upward normal.
        normal: Vec3,
    },
    /// A height grid.
    Grid(HeightGrid),
}

impl Terrain {
    /// The road plane of a road with in-plane gravity `gravity_w` and cos θ `grade_cos`.
    pub fn road_plane(gravity_w: Vec2, grade_cos: f64) -> Terrain {
        Terrain::Plane {
            normal: Vec3::new(gravity_w.x / G, gravity_w.y / G, grade_cos),
        }
    }

    /// Validate a terrain spec (`field` names it in errors).
    pub fn from_spec(field: &str, spec: &TerrainSpec) -> Result<Terrain, ModelError> {
        match spec {
            TerrainSpec::Grid(g) => Ok(Terrain::Grid(HeightGrid::new(&format!("{field}.grid"), g)?)),
        }
    }

    /// Height and normal at the world point (x, y).
    #[inline]
    pub fn at(&self, x: f64, y: f64) -> TerrainPoint {
        match self {
            Terrain::Plane { normal } => TerrainPoint {
                height: -(normal.x * x + normal.y * y) / normal.z,
                normal: *normal,
            },
            Terrain::Grid(g) => g.at(x, y),
        }
    }
}

impl HeightGrid {
    /// Validate a grid: at least 2 × 2 nodes, equal row lengths, finite heights, positive
    /// spacing.
    pub fn new(field: &str, g: &HeightGridSpec) -> Result<HeightGrid, ModelError> {
        for (k, v) in g.origin.iter().enumerate() {
            if !v.is_finite() {
                return Err(ModelError::new(format!("{field}.origin[{k}]"), format!("must be finite, got {v}")));
            }
        }
        for (k, v) in g.spacing.iter().enumerate() {
            if !(v.is_finite() && *v > 0.0) {
                return Err(ModelError::new(format!("{field}.spacing[{k}]"), format!("must be > 0, got {v}")));
            }
        }
        let ny = g.heights.len();
        let nx = g.heights.first().map_or(0, Vec::len);
        if !(2..=MAX_GRID_NODES_PER_SIDE).contains(&ny) || !(2..=MAX_GRID_NODES_PER_SIDE).contains(&nx) {
            return Err(ModelError::new(
                format!("{field}.heights"),
                format!("needs 2..{MAX_GRID_NODES_PER_SIDE} rows of 2..{MAX_GRID_NODES_PER_SIDE} values, got {ny} rows of {nx}"),
            ));
        }
        let mut heights = Vec::with_capacity(nx * ny);
        for (j, row) in g.heights.iter().enumerate() {
            if row.len() != nx {
                return Err(ModelError::new(
                    format!("{field}.heights[{j}]"),
                    format!("every row needs {nx} values (as row 0), got {}", row.len()),
                ));
            }
            for (i, h) in row.iter().enumerate() {
                if !h.is_finite() || h.abs() > 1.0e4 {
                    return Err(ModelError::new(
                        format!("{field}.heights[{j}][{i}]"),
                        format!("must be finite and within ±10000 m, got {h}"),
                    ));
                }
                heights.push(*h);
            }
        }
        Ok(HeightGrid {
            origin: Vec2::from(g.origin),
            spacing: Vec2::from(g.spacing),
            nx,
            ny,
            heights,
        })
    }

    #[inline]
    fn node(&self, i: usize, j: usize) -> f64 {
        self.heights[j * self.nx + i]
    }

    /// Cell index and local coordinate in [0, 1] along one axis; outside the grid the
    /// coordinate is clamped (the edge height holds) and the slope along it is zero.
    #[inline]
    fn locate(u: f64, n: usize) -> (usize, f64, bool) {
        let last = (n - 1) as f64;
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(u > 0.0) {
            // below the grid, or NaN (a NaN point gets the edge height; the step's
            // non-finite check ends such a run)
            (0, 0.0, false)
        } else if u >= last {
            (n - 2, 1.0, false)
        } else {
            let c = u.floor();
            (c as usize, u - c, true)
        }
    }

    /// Bilinear height and its normal at (x, y).
    pub fn at(&self, x: f64, y: f64) -> TerrainPoint {
        let (i, s, inside_x) = Self::locate((x - self.origin.x) / self.spacing.x, self.nx);
        let (j, t, inside_y) = Self::locate((y - self.origin.y) / self.spacing.y, self.ny);
        let (h00, h10, h01, h11) = (self.node(i, j), self.node(i + 1, j), self.node(i, j + 1), self.node(i + 1, j + 1));
        let height = h00 * (1.0 - s) * (1.0 - t) + h10 * s * (1.0 - t) + h01 * (1.0 - s) * t + h11 * s * t;
        // ∂h/∂x = ((h10 − h00)(1 − t) + (h11 − h01) t) / Δx, zero outside along x
        let dhdx = if inside_x { ((h10 - h00) * (1.0 - t) + (h11 - h01) * t) / self.spacing.x } else { 0.0 };
        let dhdy = if inside_y { ((h01 - h00) * (1.0 - s) + (h11 - h10) * s) / self.spacing.y } else { 0.0 };
        let k = 1.0 / (1.0 + dhdx * dhdx + dhdy * dhdy).sqrt();
        TerrainPoint {
            height,
            normal: Vec3::new(-dhdx * k, -dhdy * k, k),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(heights: Vec<Vec<f64>>) -> HeightGrid {
        HeightGrid::new("terrain.grid", &HeightGridSpec { origin: [0.0, 0.0], spacing: [1.0, 2.0], heights }).unwrap()
    }

    #[test]
    fn a_tilted_grid_is_the_plane_it_samples() {
        // h = 0.1 x − 0.05 y on nodes; bilinear reproduces a plane exactly
        let h: Vec<Vec<f64>> = (0..4).map(|j| (0..5).map(|i| 0.1 * i as f64 - 0.05 * (2.0 * j as f64)).collect()).collect();
        let g = grid(h);
        let p = g.at(2.3, 3.1);
        assert!((p.height - (0.1 * 2.3 - 0.05 * 3.1)).abs() < 1e-12);
        let n = Vec3::new(-0.1, 0.05, 1.0);
        let n = n * (1.0 / n.norm());
        assert!((p.normal - n).norm() < 1e-12);
    }

    #[test]
    fn outside_the_grid_the_edge_height_holds_and_the_ground_is_level() {
        let g = grid(vec![vec![0.0, 1.0], vec![0.0, 1.0]]);
        let p = g.at(5.0, 1.0);
        assert_eq!(p.height, 1.0);
        assert_eq!(p.normal, Vec3::new(0.0, 0.0, 1.0));
        assert_eq!(g.at(-3.0, 1.0).height, 0.0);
    }

    #[test]
    fn the_road_plane_has_the_grade_of_the_planar_road() {
        // 10 % grade downhill towards +X: z falls 0.1 per metre along X
        let theta = 0.1_f64.atan();
        let t = Terrain::road_plane(Vec2::new(G * theta.sin(), 0.0), theta.cos());
        assert!((t.at(10.0, 3.0).height + 1.0).abs() < 1e-12);
    }

    #[test]
    fn ragged_rows_and_tiny_grids_are_refused_with_the_field() {
        let e = HeightGrid::new("terrain.grid", &HeightGridSpec {
            origin: [0.0, 0.0],
            spacing: [1.0, 1.0],
            heights: vec![vec![0.0, 0.0], vec![0.0]],
        })
        .unwrap_err();
        assert!(e.to_string().contains("terrain.grid.heights[1]"), "{e}");
        let e = HeightGrid::new("terrain.grid", &HeightGridSpec { origin: [0.0, 0.0], spacing: [1.0, 0.0], heights: vec![] })
            .unwrap_err();
        assert!(e.to_string().contains("spacing[1]"), "{e}");
    }
}
