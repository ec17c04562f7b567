//! Where a pixel is sampled: the standard multisample positions, shared by every backend.

/// The standard 4× MSAA sample positions (Vulkan/D3D), in pixel units from the top-left corner.
pub const MSAA4_POSITIONS: [(f64, f64); 4] = [(0.375, 0.125), (0.875, 0.375), (0.125, 0.625), (0.625, 0.875)];

/// The sample positions of a pixel at `msaa` samples (1: the centre), from its top-left corner.
pub fn sample_positions(msaa: u32) -> &'static [(f64, f64)] {
    if msaa == 4 { &MSAA4_POSITIONS } else { &[(0.5, 0.5)] }
}
