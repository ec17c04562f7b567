//! Meshes and procedural shapes, with normals from each shape's own maths.

pub mod normals;
mod shapes;

pub use normals::{NormalReport, flat_mesh, plane_normal, smooth_normals};
pub use shapes::{cube, mesh_for, plane, sphere, torus};

use glam::Vec3;

/// A triangle mesh on the CPU, in object space: what is uploaded to the GPU and
/// what the CPU rasteriser reads. Triangles wind counter-clockwise seen from the
/// side their normals point to.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CpuMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals, one per position.
    pub normals: Vec<Vec3>,
    /// Triangle list, three indices a triangle.
    pub indices: Vec<u32>,
}

impl CpuMesh {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Appends a vertex and returns its index.
    pub fn push_vertex(&mut self, position: Vec3, normal: Vec3) -> u32 {
        self.positions.push(position);
        self.normals.push(normal);
        (self.positions.len() - 1) as u32
    }

    /// Appends triangle `(a, b, c)` wound counter-clockwise about its vertices'
    /// mean normal; zero-area triangles (e.g. at a sphere's poles) are skipped.
    /// Returns whether it was added.
    pub fn push_triangle(&mut self, a: u32, b: u32, c: u32) -> bool {
        let [pa, pb, pc] = [a, b, c].map(|i| self.positions[i as usize]);
        let face = (pb - pa).cross(pc - pa);
        if face == Vec3::ZERO {
            return false;
        }
        let mean = [a, b, c].map(|i| self.normals[i as usize]).into_iter().sum::<Vec3>();
        let tri = if face.dot(mean) >= 0.0 { [a, b, c] } else { [a, c, b] };
        self.indices.extend_from_slice(&tri);
        true
    }

    /// Reverses every triangle's winding (for mirroring transforms).
    pub fn flip_winding(&mut self) {
        for tri in self.indices.chunks_exact_mut(3) {
            tri.swap(1, 2);
        }
    }
}
