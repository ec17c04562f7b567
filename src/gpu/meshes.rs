//! Objects' drawn meshes, built and uploaded once while the shape is unchanged: a frame
//! that changes only values (a slider, the camera) rebuilds and uploads no geometry.

use crate::geometry::CpuMesh;
use crate::scene::{Object, Shading, Shape};
use std::collections::HashMap;
use std::sync::{Arc, Weak};

/// What an object's drawn mesh depends on: its shape (by value, or a glTF mesh by
/// identity), the shading (flat unwelds, ray-casting draws a proxy) and mirroring (winding).
#[derive(Clone, Debug, Hash, PartialEq, Eq)]
pub(crate) struct MeshKey {
    shape: ShapeKey,
    shading: Shading,
    mirrors: bool,
}

#[derive(Clone, Debug, Hash, PartialEq, Eq)]
enum ShapeKey {
    Sphere(u64, u32, u32),
    Plane(u64),
    Cube(u64),
    Torus(u64, u64, u32, u32),
    Mesh(usize),
}

impl MeshKey {
    pub fn of(object: &Object) -> Self {
        let shape = match object.shape {
            Shape::Sphere { radius, segments, rings } => ShapeKey::Sphere(radius.to_bits(), segments, rings),
            Shape::Plane { size } => ShapeKey::Plane(size.to_bits()),
            Shape::Cube { size } => ShapeKey::Cube(size.to_bits()),
            Shape::Torus { major, minor, segments, rings } => {
                ShapeKey::Torus(major.to_bits(), minor.to_bits(), segments, rings)
            }
            Shape::Mesh { ref mesh, .. } => ShapeKey::Mesh(Arc::as_ptr(mesh) as usize),
        };
        Self { shape, shading: object.shading, mirrors: object.transform.mirrors() }
    }
}

/// One cached mesh on both sides.
pub(crate) struct Cached<G> {
    pub cpu: Arc<CpuMesh>,
    pub gpu: G,
    /// For glTF meshes: the mesh the key's address belongs to (an address can be reused once it is freed).
    owner: Option<Weak<CpuMesh>>,
    used: bool,
}

/// The cache: entries not used by a frame are dropped after it.
pub(crate) struct MeshCache<G> {
    entries: HashMap<MeshKey, Cached<G>>,
    /// Meshes built and uploaded so far.
    pub built: u64,
}

impl<G> MeshCache<G> {
    pub fn new() -> Self {
        Self { entries: HashMap::new(), built: 0 }
    }

    /// The key of `object`'s mesh, built with `object_mesh` and uploaded with `upload` if not cached.
    pub fn get(
        &mut self,
        object: &Object,
        build: impl FnOnce(&Object) -> CpuMesh,
        upload: impl FnOnce(&CpuMesh) -> G,
    ) -> MeshKey {
        let key = MeshKey::of(object);
        let owner = match &object.shape {
            Shape::Mesh { mesh, .. } => Some(mesh),
            _ => None,
        };
        let stale = self.entries.get(&key).is_some_and(|c| match (&c.owner, owner) {
            (Some(weak), Some(mesh)) => !weak.upgrade().is_some_and(|m| Arc::ptr_eq(&m, mesh)),
            _ => false,
        });
        if stale {
            self.entries.remove(&key);
        }
        let built = &mut self.built;
        let entry = self.entries.entry(key.clone()).or_insert_with(|| {
            *built += 1;
            let cpu = Arc::new(build(object));
            let gpu = upload(&cpu);
            Cached { cpu, gpu, owner: owner.map(Arc::downgrade), used: false }
        });
        entry.used = true;
        key
    }

    pub fn entry(&self, key: &MeshKey) -> Option<&Cached<G>> {
        self.entries.get(key)
    }

    /// Drops what the last frame did not use, and starts a new frame.
    pub fn end_frame(&mut self) {
        self.entries.retain(|_, c| std::mem::take(&mut c.used));
    }

    /// Meshes held.
    pub fn len(&self) -> usize {
        self.entries.len()
    }
}

/// One object's mesh on the GPU.
pub(crate) struct GpuMesh {
    pub vertices: wgpu::Buffer,
    pub indices: wgpu::Buffer,
    pub index_count: u32,
}

/// Uploads `mesh`'s vertex and index buffers.
pub(crate) fn upload_mesh(ctx: &super::context::Context, mesh: &CpuMesh) -> GpuMesh {
    use super::layout::VertexRaw;
    use super::uniforms::upload;
    let vertices: Vec<VertexRaw> = (0..mesh.positions.len())
        .map(|i| VertexRaw {
            position: mesh.positions[i].into(),
            normal: mesh.normals[i].into(),
            uv: mesh.uv(i).into(),
            color: mesh.color(i).into(),
        })
        .collect();
    GpuMesh {
        vertices: upload(ctx, "vertices", bytemuck::cast_slice(&vertices), wgpu::BufferUsages::VERTEX),
        indices: upload(ctx, "indices", bytemuck::cast_slice(&mesh.indices), wgpu::BufferUsages::INDEX),
        index_count: mesh.indices.len() as u32,
    }
}
