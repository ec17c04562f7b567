//! Uniform packing: the frame's camera, lights and shadow views, every object's uniforms
//! at the dynamic-offset stride, and the buffers they are written to.

use super::context::Context;
use super::layout::{AreaLightsRaw, CameraRaw, ClustersRaw, LightsRaw, ObjectRaw, ShadowViewsRaw};
use crate::plan::FramePlan;
use crate::scene::{AlphaMode, NamedMaterial, Object, Scene, Shape};
use glam::{Mat3, Mat4};

/// A buffer holding `bytes`, written through the queue (unlike mapping at
/// creation, this cannot panic when the device has been lost).
pub(super) fn upload(ctx: &Context, label: &str, bytes: &[u8], usage: wgpu::BufferUsages) -> wgpu::Buffer {
    let size = (bytes.len() as u64).max(4).div_ceil(wgpu::COPY_BUFFER_ALIGNMENT) * wgpu::COPY_BUFFER_ALIGNMENT;
    let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size,
        usage: usage | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    ctx.queue.write_buffer(&buffer, 0, bytes);
    buffer
}

/// `items` in one uniform buffer, each at a stride the device's offset alignment allows,
/// bound (binding 0 of `layout`) with a dynamic offset of `index × stride` per draw.
pub(super) fn dynamic_uniforms<T: bytemuck::Pod>(
    ctx: &Context,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    items: &[T],
) -> (wgpu::BindGroup, u64) {
    let size = std::mem::size_of::<T>() as u64;
    let align = ctx.device.limits().min_uniform_buffer_offset_alignment as u64;
    let stride = size.div_ceil(align) * align;
    let mut bytes = vec![0u8; (stride * items.len().max(1) as u64) as usize];
    for (i, item) in items.iter().enumerate() {
        let at = i * stride as usize;
        bytes[at..at + size as usize].copy_from_slice(bytemuck::bytes_of(item));
    }
    let buffer = upload(ctx, label, &bytes, wgpu::BufferUsages::UNIFORM);
    let group = ctx.device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                buffer: &buffer,
                offset: 0,
                size: wgpu::BufferSize::new(size),
            }),
        }],
    });
    (group, stride)
}

/// The frame group (group 0, `layout`): camera and lights (uniform arrays, or a storage
/// buffer past their capacity); with shadowed lights their views and the maps (`maps`);
/// in clustered frames the grid's parameters, cells and light indices; with rect lights those
/// and the LTC table.
pub(super) fn frame_bind_group(
    ctx: &Context,
    layout: &wgpu::BindGroupLayout,
    scene: &Scene,
    plan: &FramePlan,
    maps: Option<&wgpu::TextureView>,
    lists: Option<&super::assign::FrameLists>,
) -> wgpu::BindGroup {
    let (width, height) = (scene.output.width, scene.output.height);
    let lights = plan.lights.to_f32();
    let area = plan.features.area_lights().then(|| AreaLightsRaw::new(&lights, plan.features.blinn, &plan.shadows));
    let view_proj = scene.camera.view_projection(width, height).as_mat4();
    let directionals = lights.directionals.len() as u32;
    let camera = CameraRaw::new(view_proj, scene.camera.eye.as_vec3(), directionals, lights.ambient);
    let camera = upload(ctx, "camera", bytemuck::bytes_of(&camera), wgpu::BufferUsages::UNIFORM);
    let lights = if plan.features.storage_lights {
        let bytes = LightsRaw::storage_bytes(&lights, &plan.shadows, plan.features.light_capacity());
        upload(ctx, "lights", &bytes, wgpu::BufferUsages::STORAGE)
    } else {
        let raw = LightsRaw::new(&lights, &plan.shadows);
        upload(ctx, "lights", bytemuck::bytes_of(&raw), wgpu::BufferUsages::UNIFORM)
    };
    let mut buffers = vec![(0, camera), (1, lights)];
    if let Some(raw) = &area {
        buffers.push((7, upload(ctx, "area-lights", bytemuck::bytes_of(raw), wgpu::BufferUsages::STORAGE)));
    }
    let maps = maps.filter(|_| plan.features.shadows());
    if maps.is_some() {
        let raw = ShadowViewsRaw::new(&plan.shadows);
        buffers.push((2, upload(ctx, "shadow-views", bytemuck::bytes_of(&raw), wgpu::BufferUsages::STORAGE)));
    }
    if let Some(grid) = &plan.clusters {
        let raw = ClustersRaw::new(grid);
        buffers.push((4, upload(ctx, "clusters", bytemuck::bytes_of(&raw), wgpu::BufferUsages::UNIFORM)));
        if lists.is_none() {
            let storage = wgpu::BufferUsages::STORAGE;
            buffers.push((5, upload(ctx, "cluster-cells", bytemuck::cast_slice(&grid.gpu_cells()), storage)));
            buffers.push((6, upload(ctx, "cluster-lights", bytemuck::cast_slice(&grid.indices), storage)));
        }
    }
    let mut entries: Vec<wgpu::BindGroupEntry> = buffers
        .iter()
        .map(|(binding, b)| wgpu::BindGroupEntry { binding: *binding, resource: b.as_entire_binding() })
        .collect();
    // Lists the GPU builds: the buffers its assignment passes fill.
    if let Some(l) = lists.filter(|_| plan.clusters.is_some()) {
        entries.push(wgpu::BindGroupEntry { binding: 5, resource: l.cells.as_entire_binding() });
        entries.push(wgpu::BindGroupEntry { binding: 6, resource: l.indices.as_entire_binding() });
    }
    if let Some(array) = maps {
        entries.push(wgpu::BindGroupEntry { binding: 3, resource: wgpu::BindingResource::TextureView(array) });
    }
    ctx.device.create_bind_group(&wgpu::BindGroupDescriptor { label: Some("frame"), layout, entries: &entries })
}

/// Every object's uniforms, in scene order: matrices, material, alpha, the eye in its
/// space, and its light list.
pub(super) fn object_uniforms(scene: &Scene, plan: &FramePlan) -> Vec<ObjectRaw> {
    scene
        .objects
        .iter()
        .zip(&plan.objects)
        .map(|(o, planned)| {
            let named = &scene.materials[o.material];
            let (model, normal) = object_matrices(o);
            let mut raw =
                ObjectRaw::new(model, normal, &named.material.to_f32(), surface_alpha(named), &planned.lights);
            raw.eye_object = eye_object(scene, o);
            raw
        })
        .collect()
}

/// The eye in the object's space and, for a sphere, its radius: what a ray-cast
/// sphere's fragments intersect their rays with.
pub fn eye_object(scene: &Scene, object: &Object) -> [f32; 4] {
    let eye = object.transform.matrix().inverse().transform_point3(scene.camera.eye);
    let radius = match object.shape {
        Shape::Sphere { radius, .. } => radius,
        _ => 0.0,
    };
    [eye.x as f32, eye.y as f32, eye.z as f32, radius as f32]
}

/// `[opacity, alpha cutoff]` of a material, as the GPU receives them.
pub fn surface_alpha(m: &NamedMaterial) -> [f32; 2] {
    let cutoff = match m.alpha {
        AlphaMode::Mask { cutoff } => cutoff as f32,
        _ => 0.0,
    };
    [m.opacity as f32, cutoff]
}

/// Model and normal matrices of an object in `f32`, as the GPU receives them.
pub fn object_matrices(object: &Object) -> (Mat4, Mat3) {
    (object.transform.matrix().as_mat4(), object.transform.normal_matrix().as_mat3())
}
