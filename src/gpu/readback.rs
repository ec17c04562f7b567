//! Copying a rendered texture back into a [`Frame`].

use super::context::Context;
use crate::error::{Error, Result};
use crate::output::Frame;

/// Bytes per texel of the float formats shade renders into.
fn texel_bytes(format: wgpu::TextureFormat) -> u32 {
    match format {
        wgpu::TextureFormat::Rgba16Float => 8,
        _ => 16,
    }
}

/// Submits `encoder` with a copy of `texture` appended, waits, and returns the pixels.
pub fn read_frame(
    ctx: &Context,
    encoder: wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    width: u32,
    height: u32,
    format: wgpu::TextureFormat,
) -> Result<Frame> {
    let texel = texel_bytes(format);
    let bytes = read_texture(ctx, encoder, texture, (width, height), texel)?;
    let pixels = if texel == 16 {
        bytemuck::pod_collect_to_vec::<u8, [f32; 4]>(&bytes)
    } else {
        let halves = bytemuck::pod_collect_to_vec::<u8, [half::f16; 4]>(&bytes);
        halves.iter().map(|h| h.map(f32::from)).collect()
    };
    Ok(Frame { width, height, pixels })
}

/// Submits `encoder` with a copy of the `width × height` corner of `texture` (`texel` bytes
/// per texel) appended, waits, and returns its bytes row after row, without the padding
/// that copies to buffers align rows to.
pub fn read_texture(
    ctx: &Context,
    mut encoder: wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    (width, height): (u32, u32),
    texel: u32,
) -> Result<Vec<u8>> {
    let row = (width * texel).div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: row as u64 * height as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout { offset: 0, bytes_per_row: Some(row), rows_per_image: Some(height) },
        },
        wgpu::Extent3d { width, height, depth_or_array_layers: 1 },
    );
    ctx.queue.submit([encoder.finish()]);
    let view = map_read(ctx, &buffer)?;
    let packed = (width * texel) as usize;
    Ok(view.chunks_exact(row as usize).flat_map(|r| &r[..packed]).copied().collect())
}

/// Maps a `MAP_READ` buffer once the queued work is done and copies its bytes out.
pub fn map_read(ctx: &Context, buffer: &wgpu::Buffer) -> Result<Vec<u8>> {
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    ctx.device.poll(wgpu::PollType::wait_indefinitely()).map_err(|_| Error::DeviceLost)?;
    rx.recv().map_err(|_| Error::Internal("readback was never mapped"))?.map_err(|e| Error::Readback(Box::new(e)))?;
    let bytes = slice.get_mapped_range().map_err(|e| Error::Readback(Box::new(e)))?.to_vec();
    buffer.unmap();
    Ok(bytes)
}

/// Copies `buffer` (which must allow `COPY_SRC`) into a mappable one, waits, and returns its bytes.
pub fn read_buffer(ctx: &Context, buffer: &wgpu::Buffer) -> Result<Vec<u8>> {
    let copy = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("buffer readback"),
        size: buffer.size(),
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = ctx.device.create_command_encoder(&Default::default());
    encoder.copy_buffer_to_buffer(buffer, 0, &copy, 0, buffer.size());
    ctx.queue.submit([encoder.finish()]);
    map_read(ctx, &copy)
}
