//! Procedural shapes: sphere, plane, cube and torus, with analytic normals.

use super::CpuMesh;
use glam::{DVec3, Vec2, Vec3, Vec3Swizzles};
use std::f64::consts::{PI, TAU};

/// A procedural shape in its own object space.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// UV sphere at the origin: `segments` around × `rings` pole to pole.
    Sphere {
        /// Radius.
        radius: f64,
        /// Divisions around the Y axis.
        segments: u32,
        /// Divisions from pole to pole.
        rings: u32,
    },
    /// Square in the XZ plane, normal +Y.
    Plane {
        /// Side length.
        size: f64,
    },
    /// Axis-aligned cube centred at the origin.
    Cube {
        /// Side length.
        size: f64,
    },
    /// A triangle mesh (from a glTF file), in its own object space.
    Mesh {
        /// Where it came from, for messages.
        name: String,
        /// The triangles, with unit normals.
        mesh: std::sync::Arc<CpuMesh>,
    },
    /// Torus around the Y axis.
    Torus {
        /// Distance from the centre to the tube's centre.
        major: f64,
        /// Radius of the tube.
        minor: f64,
        /// Divisions around the Y axis.
        segments: u32,
        /// Divisions around the tube.
        rings: u32,
    },
}

/// The object-space mesh of a shape.
pub fn mesh_for(shape: &Shape) -> CpuMesh {
    match *shape {
        Shape::Sphere { radius, segments, rings } => sphere(radius, segments, rings),
        Shape::Plane { size } => plane(size),
        Shape::Cube { size } => cube(size),
        Shape::Torus { major, minor, segments, rings } => torus(major, minor, segments, rings),
        Shape::Mesh { ref mesh, .. } => (**mesh).clone(),
    }
}

/// A `(rows + 1) × (cols + 1)` vertex grid over `(u, v) ∈ [0,1]²` from a surface
/// function returning position and unit normal, two triangles a cell. Texture
/// coordinates are `(j / cols, i / rows)`: u around, v from the first row down.
fn grid(rows: u32, cols: u32, surface: impl Fn(u32, u32) -> (DVec3, DVec3)) -> CpuMesh {
    let mut mesh = CpuMesh::default();
    for i in 0..=rows {
        for j in 0..=cols {
            let (p, n) = surface(i, j);
            let uv = Vec2::new(j as f32 / cols as f32, i as f32 / rows as f32);
            mesh.push_vertex_uv(p.as_vec3(), n.as_vec3(), uv);
        }
    }
    let at = |i: u32, j: u32| i * (cols + 1) + j;
    for i in 0..rows {
        for j in 0..cols {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            mesh.push_triangle(a, b, c);
            mesh.push_triangle(a, c, d);
        }
    }
    mesh
}

/// UV sphere: `p(θ, φ) = r (sin θ sin φ, cos θ, sin θ cos φ)`, `n = p / r`,
/// θ = π·i/rings pole to pole, φ = 2π·j/segments around +Y. The poles are exact
/// (sin θ = 0 there), so the pole normal is exactly ±Y.
pub fn sphere(radius: f64, segments: u32, rings: u32) -> CpuMesh {
    grid(rings, segments, |i, j| {
        let theta = PI * i as f64 / rings as f64;
        let (sin_t, cos_t) = if i == 0 {
            (0.0, 1.0)
        } else if i == rings {
            (0.0, -1.0)
        } else {
            theta.sin_cos()
        };
        let (sin_p, cos_p) = (TAU * j as f64 / segments as f64).sin_cos();
        let n = DVec3::new(sin_t * sin_p, cos_t, sin_t * cos_p);
        (n * radius, n)
    })
}

/// Torus around +Y: centre circle `c(φ) = R (sin φ, 0, cos φ)`, tube direction
/// `d(φ, θ) = (sin φ cos θ, sin θ, cos φ cos θ)`, `p = c + r d`, `n = d`.
pub fn torus(major: f64, minor: f64, segments: u32, rings: u32) -> CpuMesh {
    grid(rings, segments, |i, j| {
        let (sin_t, cos_t) = (TAU * i as f64 / rings as f64).sin_cos();
        let (sin_p, cos_p) = (TAU * j as f64 / segments as f64).sin_cos();
        let d = DVec3::new(sin_p * cos_t, sin_t, cos_p * cos_t);
        (DVec3::new(sin_p, 0.0, cos_p) * major + d * minor, d)
    })
}

/// Square of side `size` in the XZ plane, centred at the origin, normal +Y.
pub fn plane(size: f64) -> CpuMesh {
    let mut mesh = CpuMesh::default();
    quad(&mut mesh, Vec3::ZERO, Vec3::X, Vec3::Z, Vec3::Y, size as f32 / 2.0);
    mesh
}

/// Axis-aligned cube of side `size` centred at the origin: 24 vertices, face normals.
pub fn cube(size: f64) -> CpuMesh {
    let h = size as f32 / 2.0;
    let mut mesh = CpuMesh::default();
    for axis in [Vec3::X, Vec3::Y, Vec3::Z] {
        let (u, v) = (axis.yzx(), axis.zxy());
        for n in [axis, -axis] {
            quad(&mut mesh, n * h, u, v, n, h);
        }
    }
    mesh
}

/// Adds the square `centre ± half·u ± half·v` with normal `n`, texture coordinates
/// running from (0, 0) at `−u −v` to (1, 1) at `+u +v`.
fn quad(mesh: &mut CpuMesh, centre: Vec3, u: Vec3, v: Vec3, n: Vec3, half: f32) {
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let [a, b, c, d] = corners.map(|(su, sv): (f32, f32)| {
        let uv = Vec2::new((su + 1.0) / 2.0, (sv + 1.0) / 2.0);
        mesh.push_vertex_uv(centre + (u * su + v * sv) * half, n, uv)
    });
    mesh.push_triangle(a, b, c);
    mesh.push_triangle(a, c, d);
}
