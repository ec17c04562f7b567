//! Meshes and procedural shapes, with normals from each shape's own maths.

pub mod normals;
mod shapes;
mod transform;

pub use normals::{NormalReport, flat_mesh, plane_normal, smooth_normals};
pub use shapes::{Shape, cube, mesh_for, plane, sphere, torus};
pub use transform::Transform;

use glam::{Vec2, Vec3, Vec4};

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
    /// Texture coordinates (u right, v down), one per position; empty when the mesh has none.
    pub uvs: Vec<Vec2>,
    /// Linear RGBA vertex colours, one per position; empty when the mesh has none.
    pub colors: Vec<Vec4>,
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

    /// Appends a vertex with texture coordinates (for meshes that have them) and returns its index.
    pub fn push_vertex_uv(&mut self, position: Vec3, normal: Vec3, uv: Vec2) -> u32 {
        self.uvs.push(uv);
        self.push_vertex(position, normal)
    }

    /// Appends a copy of `from`'s vertex `i` with a new normal, carrying its texture
    /// coordinates and colour where `from` has them; returns the new index.
    pub fn copy_vertex(&mut self, from: &CpuMesh, i: u32, normal: Vec3) -> u32 {
        let i = i as usize;
        if let Some(&uv) = from.uvs.get(i) {
            self.uvs.push(uv);
        }
        if let Some(&c) = from.colors.get(i) {
            self.colors.push(c);
        }
        self.push_vertex(from.positions[i], normal)
    }

    /// Texture coordinates of vertex `i` ((0, 0) for a mesh without them).
    pub fn uv(&self, i: usize) -> Vec2 {
        self.uvs.get(i).copied().unwrap_or(Vec2::ZERO)
    }

    /// Colour of vertex `i` (opaque white for a mesh without colours).
    pub fn color(&self, i: usize) -> Vec4 {
        self.colors.get(i).copied().unwrap_or(Vec4::ONE)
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
