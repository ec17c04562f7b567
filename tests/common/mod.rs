//! Helpers shared by the integration tests: the crate `shade-test-common` (this folder's
//! Cargo.toml), which each test names `common` (`use shade_test_common as common;`).
#![allow(dead_code)]
pub mod scenes;

pub mod skip;

use shade::compare::{Stats, compare, write_report};
use shade::{Frame, Renderer, Scene};
use std::path::{Path, PathBuf};

/// The repository's root: this crate lies in `tests/common/`.
pub fn root() -> &'static Path {
    let here = Path::new(env!("CARGO_MANIFEST_DIR"));
    here.parent().and_then(Path::parent).unwrap_or(here)
}

/// A headless renderer on the test machine's adapter (lavapipe in CI).
pub fn renderer() -> Renderer {
    match Renderer::headless() {
        Ok(r) => r,
        Err(e) => panic!("GPU tests need a Vulkan adapter (lavapipe: apt-get install mesa-vulkan-drivers): {e}"),
    }
}

/// A renderer on a device that offers a storage binding of only `bytes` (what a smaller
/// device does with many lights).
#[allow(dead_code)]
pub fn renderer_with_storage(bytes: u64) -> Renderer {
    let ctx = shade::gpu::Context::headless_limited(|l| l.max_storage_buffer_binding_size = bytes)
        .unwrap_or_else(|e| panic!("GPU tests need a Vulkan adapter: {e}"));
    Renderer::new(ctx).unwrap_or_else(|e| panic!("renderer: {e}"))
}

/// Folder for a test's images: `target/test-output/<test>/`.
pub fn output_dir(test: &str) -> PathBuf {
    root().join("target/test-output").join(test)
}

/// The example scenes: the `.toml` files directly in `assets/scenes/`, sorted (not
/// `assets/scenes/generated/`, the 100 000-light scenes `examples/generate_scenes` writes).
#[allow(dead_code)]
pub fn example_scenes() -> Vec<PathBuf> {
    let dir = root().join("assets/scenes");
    let entries = std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display()));
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
}

/// Tolerances an image comparison must meet.
#[derive(Clone, Copy, Debug)]
pub struct Tolerance {
    /// Largest allowed mean difference in 8-bit steps.
    pub mean_steps: f64,
    /// Largest allowed 99th-percentile difference in 8-bit steps.
    pub p99_steps: u32,
    /// Largest allowed maximum difference in 8-bit steps.
    pub max_steps: u32,
    /// Largest allowed fraction of compared pixels with a channel over `threshold` steps.
    pub over_fraction: f64,
    /// Step threshold for `over_fraction`.
    pub threshold: u32,
}

/// Compares and, on failure, writes actual/expected/diff under `target/test-output/<test>/`
/// and panics with the statistics and the folder.
pub fn assert_close(test: &str, actual: &Frame, expected: &Frame, mask: Option<&[bool]>, tol: Tolerance) -> Stats {
    let stats = compare(actual, expected, mask, tol.threshold);
    let over = stats.pixels_over_threshold as f64 / stats.pixels.max(1) as f64;
    let ok = stats.pixels > 0
        && stats.mean_steps <= tol.mean_steps
        && stats.p99_steps <= tol.p99_steps
        && stats.max_steps <= tol.max_steps
        && over <= tol.over_fraction;
    if !ok {
        let dir = write_report(&output_dir(test), actual, expected).map(|d| d.display().to_string());
        let worst = worst_pixels(actual, expected, mask, 5);
        panic!(
            "{test}: images differ beyond {tol:?}\n{stats}\nworst compared pixels (x, y: steps, actual, expected):\n{worst}\nimages: {}",
            dir.unwrap_or_else(|e| e.to_string())
        );
    }
    stats
}

/// Each pixel's largest difference from a neighbour (of 8), in 8-bit steps over the channels.
pub fn gradient(frame: &Frame) -> Vec<u8> {
    use shade::output::encode_srgb8;
    let (w, h) = (frame.width as i64, frame.height as i64);
    let code =
        |x: i64, y: i64, c: usize| encode_srgb8(frame.pixels[(y.clamp(0, h - 1) * w + x.clamp(0, w - 1)) as usize][c]);
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let channel = |c: usize| {
                let centre = code(x, y, c);
                (-1..=1)
                    .flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)))
                    .map(|(dx, dy)| code(x + dx, y + dy, c).abs_diff(centre))
                    .max()
                    .unwrap_or(0)
            };
            (0..3).map(channel).max().unwrap_or(0)
        })
        .collect()
}

/// Pixels with a neighbour (of 8) more than `steps` 8-bit steps away in some channel.
pub fn steep(frame: &Frame, steps: u8) -> Vec<bool> {
    gradient(frame).into_iter().map(|g| g > steps).collect()
}

/// How far a conformant driver may move a vertex, in pixels, along x and along y. Vulkan
/// requires `subPixelPrecisionBits` ≥ 4 — vertices land on a grid of 1/16 pixel — and does
/// not say how a position is rounded onto that grid, so a vertex may land up to one grid
/// step away in each axis: 1/16 px, not the half step (1/32) rounding to nearest would
/// give. Lavapipe (and the CPU rasteriser) snap to 1/256. Every test that allows for a
/// driver's snapping uses this value.
pub const SNAP_PX: f64 = 1.0 / 16.0;

/// The one step every per-pixel bound adds: the f32 arithmetic of the shading (≲ 0.02 step
/// at the tightest highlight here), a 16-bit float target (2⁻¹¹ relative, ≲ 0.06 step) and
/// the rounding of the encoded value.
pub const ARITHMETIC_STEPS: f64 = 1.0;

/// The bound at one pixel and channel on any conformant driver, in 8-bit steps of the
/// sRGB-encoded value (before rounding): how much the value changes when the geometry moves
/// by the driver's snapping ([`SNAP_PX`]: the truth shaded at the moved sample positions,
/// and every fragment the snapped geometry may bring over a sample — see
/// `truth_raster.rs`, `Raster::judge`), plus how much the texture lookups may differ within
/// the filtering rules (sub-texel and LOD precision), plus [`ARITHMETIC_STEPS`].
pub fn pixel_bound(snapping_steps: f64, texture_steps: f64) -> f64 {
    snapping_steps + texture_steps + ARITHMETIC_STEPS
}

/// A linear value in 8-bit steps of its IEC 61966-2-1 encoding (clamped to [0, 1], not rounded).
pub fn srgb_steps(v: f32) -> f64 {
    let v = (v as f64).clamp(0.0, 1.0);
    255.0 * if v <= 0.0031308 { v * 12.92 } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 }
}

/// What a per-pixel bound comparison found.
#[derive(Clone, Copy, Debug, Default)]
pub struct BoundStats {
    /// Pixels compared.
    pub compared: usize,
    /// Mean and largest error in steps (the largest channel's, unrounded).
    pub mean: f64,
    pub max: f64,
    /// The largest share of its bound a pixel used.
    pub used: f64,
    /// The mean bound, in steps.
    pub mean_bound: f64,
}

impl std::fmt::Display for BoundStats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} pixels, error mean {:.3} max {:.2} steps, bound mean {:.2} steps, at most {:.0} % of a pixel's bound used",
            self.compared,
            self.mean,
            self.max,
            self.mean_bound,
            self.used * 100.0
        )
    }
}

/// Every pixel with a bound (`None`: not compared) must lie within it in every channel;
/// otherwise writes actual/expected/diff under `target/test-output/<test>/` and panics with
/// the worst pixels (and `explain(x, y)` of the worst).
pub fn assert_within_bounds(
    test: &str,
    actual: &Frame,
    expected: &Frame,
    bound: &[Option<[f64; 3]>],
    explain: impl Fn(u32, u32) -> String,
) -> BoundStats {
    assert_eq!((actual.width, actual.height), (expected.width, expected.height), "{test}: frame sizes");
    let mut stats = BoundStats::default();
    let mut bad: Vec<(f64, usize, f64, f64)> = vec![];
    let (mut sum, mut sum_bound) = (0.0, 0.0);
    for (i, b) in bound.iter().enumerate() {
        let Some(b) = b else { continue };
        let (a, e) = (actual.pixels[i], expected.pixels[i]);
        let mut err = 0.0f64;
        for c in 0..3 {
            let d = (srgb_steps(a[c]) - srgb_steps(e[c])).abs();
            err = err.max(d);
            stats.used = stats.used.max(d / b[c]);
            if d > b[c] {
                bad.push((d - b[c], i, d, b[c]));
            }
        }
        stats.compared += 1;
        stats.max = stats.max.max(err);
        sum += err;
        sum_bound += b.iter().fold(0.0f64, |m, v| m.max(*v));
    }
    stats.mean = sum / stats.compared.max(1) as f64;
    stats.mean_bound = sum_bound / stats.compared.max(1) as f64;
    if let Some(&(_, first, _, _)) = bad.iter().max_by(|a, b| a.0.total_cmp(&b.0)) {
        bad.sort_by(|a, b| b.0.total_cmp(&a.0));
        let w = actual.width as usize;
        let worst: Vec<String> = bad
            .iter()
            .take(8)
            .map(|&(_, i, d, b)| {
                let (a, e) = (actual.pixels[i], expected.pixels[i]);
                format!("  {}, {}: {d:.2} steps > bound {b:.2}, actual {a:?}, expected {e:?}", i % w, i / w)
            })
            .collect();
        let dir = write_report(&output_dir(test), actual, expected).map(|d| d.display().to_string());
        panic!(
            "{test}: {} of {} compared channels beyond their bound ({stats})\n{}\nthe worst pixel:\n{}images: {}",
            bad.len(),
            stats.compared * 3,
            worst.join("\n"),
            explain((first % w) as u32, (first / w) as u32),
            dir.unwrap_or_else(|e| e.to_string())
        );
    }
    stats
}

/// The `n` compared pixels with the largest difference in 8-bit steps, one line each.
fn worst_pixels(actual: &Frame, expected: &Frame, mask: Option<&[bool]>, n: usize) -> String {
    use shade::output::encode_srgb8;
    let mut all: Vec<(u32, usize)> = (0..actual.pixels.len())
        .filter(|&i| mask.is_none_or(|m| m[i]))
        .map(|i| {
            let steps = (0..3).map(|c| encode_srgb8(actual.pixels[i][c]).abs_diff(encode_srgb8(expected.pixels[i][c])));
            (steps.max().unwrap_or(0) as u32, i)
        })
        .collect();
    all.sort_by(|a, b| b.cmp(a));
    let w = actual.width as usize;
    all.iter()
        .take(n)
        .map(|&(s, i)| format!("  {}, {}: {s}, {:?}, {:?}", i % w, i / w, actual.pixels[i], expected.pixels[i]))
        .collect::<Vec<_>>()
        .join("\n")
}

/// Renders on the GPU, panicking with the error.
pub fn gpu(renderer: &mut Renderer, scene: &Scene) -> Frame {
    renderer.render(scene).unwrap_or_else(|e| panic!("{}: GPU render failed: {e}", scene.name))
}

/// A base64 data URI holding `bytes`.
pub fn b64(bytes: &[u8]) -> String {
    use base64::Engine;
    format!("data:application/octet-stream;base64,{}", base64::engine::general_purpose::STANDARD.encode(bytes))
}

/// Little-endian bytes of `f32`s.
pub fn f32s(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

/// The seeded generator the benchmarks' random scenes use too.
#[allow(unused_imports)]
pub use shade::random::Rng;

/// Whether the adapter is lavapipe, whose rasteriser the CPU reference mirrors to the bit:
/// vertices snapped to 1/256 pixel, its fill rule, its texture filter weights and level of
/// detail. Other conformant drivers may snap as coarsely as the Vulkan specification allows
/// (`subPixelPrecisionBits` ≥ 4: a vertex may move [`SNAP_PX`], 1/16 pixel) and filter with as
/// few as 4 sub-texel bits (`subTexelPrecisionBits` ≥ 4), so pixels on a facet edge can belong
/// to either triangle there, and texel weights differ by up to 1/16.
pub fn mirrors_cpu_raster(renderer: &Renderer) -> bool {
    let info = renderer.context().adapter.get_info();
    info.name.contains("llvmpipe") || info.driver.contains("llvmpipe")
}

/// The CPU rasteriser's frame and what covers each pixel, for a comparison with the GPU
/// under the specification's per-pixel bound ([`Reference::bound`], [`Reference::assert_within`]).
pub struct Reference {
    /// The traced CPU frame.
    pub traced: shade::reference::Traced,
    /// The CPU frames with every vertex moved by [`SNAP_PX`] diagonally in each of the four
    /// directions (`shade::reference::raster::draw_moved`), drawn when [`Reference::bound`]
    /// first needs them (the comparisons still on the older rule never do).
    moved: std::cell::OnceCell<Vec<Frame>>,
    /// The frame as prepared, and the precision, for drawing the moved frames.
    prepared: shade::prepare::Prepared,
    precision: shade::reference::Precision,
    /// Whether the GPU snaps and fills as the CPU does (lavapipe). The bound does not depend
    /// on it: it is what any conformant driver must meet.
    pub exact_raster: bool,
    /// Whether the scene samples textures (their lookups' precision adds to the bound).
    pub textured: bool,
}

impl Reference {
    /// Rasterises `scene` on the CPU for comparison with `renderer`'s frames, as drawn and
    /// with its vertices moved by the snapping a driver may do.
    pub fn new(renderer: &Renderer, scene: &Scene, precision: shade::reference::Precision) -> Self {
        Self::with(renderer, scene, &Default::default(), precision)
    }

    /// [`Reference::new`] of the frame `request` prepares (plan options as the GPU frame's).
    pub fn with(
        renderer: &Renderer,
        scene: &Scene,
        request: &shade::prepare::Request,
        precision: shade::reference::Precision,
    ) -> Self {
        use shade::plan::Capabilities;
        use shade::prepare::Prepared;
        let prepared = Prepared::new(scene, request, &Capabilities::CPU).expect("the scene prepares");
        let traced = shade::reference::raster::draw(&prepared, precision);
        Self {
            traced,
            moved: std::cell::OnceCell::new(),
            prepared,
            precision,
            exact_raster: mirrors_cpu_raster(renderer),
            textured: shade::plan::FeatureSet::of(scene).textures,
        }
    }

    /// The CPU frames with every vertex moved by [`SNAP_PX`] diagonally each way.
    fn moved(&self) -> &[Frame] {
        self.moved.get_or_init(|| {
            let s = SNAP_PX;
            let moves = [(-s, -s), (s, -s), (-s, s), (s, s)].map(|(x, y)| glam::DVec2::new(x, y));
            // Each vertex may move SNAP_PX along each axis, so one may come 2√2·SNAP_PX nearer
            // the line through the other two.
            let sliver = 2.0 * std::f64::consts::SQRT_2 * s;
            let frames = shade::reference::raster::draw_moved(&self.prepared, self.precision, &moves, sliver);
            frames.into_iter().map(|t| t.frame).collect()
        })
    }

    /// The CPU frame.
    pub fn frame(&self) -> &Frame {
        &self.traced.frame
    }

    /// Per pixel and channel, the largest difference in 8-bit steps (of the sRGB-encoded
    /// value, before rounding) a conformant driver may show: [`pixel_bound`], as the truth
    /// makes it (`truth_raster.rs`, `Raster::judge`), with
    ///
    /// - the snapping term: the largest change of the pixel's value when every vertex moves
    ///   by [`SNAP_PX`] diagonally in each of the four directions (on a box a linear value and
    ///   a straight edge both show their extremes at the corners) — the CPU rasteriser drawn
    ///   with its vertices moved, so coverage changes (a facet edge, silhouette or occlusion
    ///   edge crossing a sample, another MSAA sample covered) and shading discontinuities
    ///   (a hard cone edge, the specular gate) within that distance are in it; the moved
    ///   frames also draw the back faces seen edge on whose winding vertices moved
    ///   independently (each by up to `SNAP_PX` per axis) could turn;
    /// - in textured scenes, the lookups' precision: with 4 sub-texel bits
    ///   (`subTexelPrecisionBits` ≥ 4) a bilinear weight is the exact one at a position up to
    ///   1/16 texel away (within a pixel for texels up to 16 px wide), and another level of
    ///   detail blends the same neighbourhood's texels, so the value stays within what its 8
    ///   neighbours show: the largest difference to one of them.
    ///
    /// Every pixel has a bound: nothing is left out, and on every driver the same.
    pub fn bound(&self) -> Vec<[f64; 3]> {
        let frame = self.frame();
        let (w, h) = (frame.width as i64, frame.height as i64);
        let e = |p: &[f32; 4]| [0, 1, 2].map(|c| srgb_steps(p[c]));
        let steps: Vec<[f64; 3]> = frame.pixels.iter().map(e).collect();
        let at = |x: i64, y: i64| (x >= 0 && y >= 0 && x < w && y < h).then(|| (y * w + x) as usize);
        (0..w * h)
            .map(|i| {
                let (x, y, i) = (i % w, i / w, i as usize);
                let c = steps[i];
                let mut spread = [0.0f64; 3];
                for m in self.moved() {
                    let p = e(&m.pixels[i]);
                    for k in 0..3 {
                        spread[k] = spread[k].max((p[k] - c[k]).abs());
                    }
                }
                let mut reach = [0.0f64; 3];
                if self.textured {
                    for j in (-1..=1).flat_map(|dy| (-1..=1).filter_map(move |dx| at(x + dx, y + dy))) {
                        for k in 0..3 {
                            reach[k] = reach[k].max((steps[j][k] - c[k]).abs());
                        }
                    }
                }
                std::array::from_fn(|k| pixel_bound(spread[k], reach[k]))
            })
            .collect()
    }

    /// Asserts that `gpu` lies within [`Self::bound`] of the CPU frame at every pixel (of
    /// `mask` where given), and that at least half the pixels the CPU covers were compared;
    /// otherwise writes the images under `target/test-output/<test>/` and panics.
    pub fn assert_within(&self, test: &str, gpu: &Frame, mask: Option<&[bool]>) -> BoundStats {
        let bound: Vec<Option<[f64; 3]>> =
            self.bound().into_iter().enumerate().map(|(i, b)| mask.is_none_or(|m| m[i]).then_some(b)).collect();
        let frame = self.frame();
        let w = frame.width as i64;
        let explain = |x: u32, y: u32| {
            let (x, y) = (x as i64, y as i64);
            let mut s = String::from("  the CPU's 3×3 neighbourhood (sRGB steps; triangle):\n");
            for dy in -1..=1 {
                let row: Vec<String> = (-1..=1)
                    .map(|dx| {
                        let (px, py) = (x + dx, y + dy);
                        if px < 0 || py < 0 || px >= w || py >= frame.height as i64 {
                            return "       -".into();
                        }
                        let i = (py * w + px) as usize;
                        let p = frame.pixels[i];
                        let v = [0, 1, 2].map(|c| format!("{:.1}", srgb_steps(p[c])));
                        format!("{} ({})", v.join("/"), self.traced.facets[i] as i32)
                    })
                    .collect();
                s += &format!("    {}\n", row.join("  "));
            }
            s
        };
        let stats = assert_within_bounds(test, gpu, frame, &bound, explain);
        let hits = self.traced.objects.iter().filter(|&&o| o != shade::reference::NO_OBJECT).count();
        let compared_hits = bound
            .iter()
            .zip(&self.traced.objects)
            .filter(|(b, o)| b.is_some() && **o != shade::reference::NO_OBJECT)
            .count();
        assert!(
            2 * compared_hits >= hits && stats.compared > 0,
            "{test}: only {compared_hits} of the {hits} pixels the CPU covers compared"
        );
        stats
    }

    // The old masks and tolerances, still used by tests/gpu_vs_cpu.rs, gltf.rs,
    // raycast_sphere.rs, stability.rs, tessellation.rs, textures.rs and shadows.rs (the shadow
    // work's file): they leave steep pixels and facet edges out and allow a 255-step maximum
    // elsewhere than on lavapipe. Those tests do not yet meet `assert_within` on both drivers:
    // on SwiftShader texture lookups differ beyond the neighbourhood term (level of detail),
    // ray-cast silhouettes and MSAA extrapolation at slivers disagree; on lavapipe a hard spot
    // cone at a cube's silhouette (MSAA) and a shadow-map edge do.

    /// Interior pixels: no coverage edge in either frame and no occlusion edge within
    /// `radius`; on other drivers also no facet edge within one pixel, and not steep: where
    /// a neighbour differs by more than 16 steps, a sample moved by [`SNAP_PX`] (1/16 pixel)
    /// changes the value by more than the step a comparison allows.
    pub fn interior(&self, gpu: &Frame, radius: i32) -> Vec<bool> {
        let width = gpu.width;
        let mut mask = shade::compare::interior_mask(gpu, self.frame(), radius);
        shade::compare::exclude_id_edges(&mut mask, &self.traced.objects, width, radius);
        if !self.exact_raster {
            shade::compare::exclude_id_edges(&mut mask, &self.traced.facets, width, 1);
            for (m, steep) in mask.iter_mut().zip(steep(self.frame(), 16)) {
                *m &= !steep;
            }
        }
        mask
    }

    /// The whole frame on lavapipe; on other drivers, all but the pixels within one pixel of
    /// a change of triangle (facet edges, silhouettes, occlusion edges), where a vertex moved
    /// by the [`SNAP_PX`] the specification allows can change which triangle, or whether any,
    /// covers a sample, and the steep ones (see [`Self::interior`]). Coverage away from edges
    /// stays compared: a missing object still fails.
    pub fn whole(&self) -> Option<Vec<bool>> {
        if self.exact_raster {
            return None;
        }
        let mut mask: Vec<bool> = steep(self.frame(), 16).iter().map(|s| !s).collect();
        shade::compare::exclude_id_edges(&mut mask, &self.traced.facets, self.frame().width, 1);
        Some(mask)
    }

    /// `tol` where the GPU rasterises as the CPU does; on other drivers, up to 0.05 % of the
    /// pixels may exceed its threshold by any amount: pixels on a discontinuity of the
    /// shading (a hard cone edge, a shadow edge, the specular gate at a facet's terminator)
    /// flip when the geometry moves by the [`SNAP_PX`] the specification allows.
    pub fn tolerance(&self, tol: Tolerance) -> Tolerance {
        if self.exact_raster {
            return tol;
        }
        // A tolerance that bounds the maximum gets the outliers; one that already allows them keeps its share.
        let over_fraction = if tol.max_steps < 255 { tol.over_fraction.min(5e-4) } else { tol.over_fraction };
        Tolerance { max_steps: 255, over_fraction, ..tol }
    }

    /// A textured comparison's `tol` on this driver: as given on lavapipe, whose filter
    /// weights (8 sub-texel bits) and level of detail the CPU mirrors; elsewhere the
    /// specification allows 4 sub-texel bits (`subTexelPrecisionBits` ≥ 4: a bilinear weight
    /// off by up to 1/16, a third of a step per unit of texel contrast... up to ~6 steps at
    /// a saturated checker's edges) and its own LOD arithmetic (trilinear blends differ by up
    /// to ~4 steps with the exact log₂): twice the mean, 2 more steps at p99, 5× the share
    /// of pixels over the threshold, as measured on SwiftShader (mean 0.23, p99 2, 1.25 %).
    pub fn texture_tolerance(&self, tol: Tolerance) -> Tolerance {
        if self.exact_raster {
            return tol;
        }
        Tolerance {
            mean_steps: tol.mean_steps * 2.0,
            p99_steps: tol.p99_steps + 2,
            max_steps: 255,
            over_fraction: tol.over_fraction * 5.0,
            threshold: tol.threshold,
        }
    }
}

/// Runs compute entry point `entry` of `source` over `rows` invocations (workgroups of 64)
/// with `input` at binding 0 (read-only storage) and an output buffer of `output_size`
/// bytes at binding 1; returns the output's bytes.
pub fn run_compute(source: &str, entry: &str, input: &[u8], rows: usize, output_size: usize) -> Vec<u8> {
    use wgpu::util::DeviceExt;
    let renderer = renderer();
    let ctx = renderer.context();
    let device = &ctx.device;
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(entry),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: None,
        module: &module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    });
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("inputs"),
        contents: input,
        usage: wgpu::BufferUsages::STORAGE,
    });
    let size = output_size as u64;
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("outputs"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: None,
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[
            wgpu::BindGroupEntry { binding: 0, resource: input.as_entire_binding() },
            wgpu::BindGroupEntry { binding: 1, resource: output.as_entire_binding() },
        ],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.dispatch_workgroups((rows as u32).div_ceil(64), 1, 1);
    }
    encoder.copy_buffer_to_buffer(&output, 0, &readback, 0, size);
    ctx.queue.submit([encoder.finish()]);
    readback.slice(..).map_async(wgpu::MapMode::Read, |r| r.expect("readback maps"));
    device.poll(wgpu::PollType::wait_indefinitely()).expect("device alive");
    let view = readback.slice(..).get_mapped_range().expect("mapped");
    view.to_vec()
}

/// The area-light parity harness: the WGSL functions `diffuse` and `specular` of
/// `shaders/fragments/area.wgsl` over the light array `area_lights.{array}` on a grid of
/// points, normals, views and shininesses built from integers (exact on both sides,
/// [`area_parity_inputs`]), for each of 16 lights (binding 0, as the renderer binds them, with
/// the Phong table): its entry point is `area_parity_main`.
pub fn area_parity_main(array: &str, diffuse: &str, specular: &str) -> String {
    format!(
        r#"
@group(0) @binding(0) var<storage, read> area_lights: AreaLights;
@group(0) @binding(1) var<storage, read_write> parity_out: array<vec4<f32>>;

const PARITY_ALPHAS = array<f32, 5>(0.0, 1.0, 32.0, 1000.0, 10000.0);

@compute @workgroup_size(64)
fn area_parity_main(@builtin(global_invocation_id) id: vec3<u32>) {{
    let i = id.x;
    if i >= arrayLength(&parity_out) {{
        return;
    }}
    let light = area_lights.{array}[i % 16u];
    let x = vec3<f32>(f32((i / 16u) % 9u) * 0.5 - 2.0, 0.0, f32((i / 144u) % 9u) * 0.5 - 2.0);
    let n = normalize(vec3<f32>(f32((i / 1296u) % 3u) * 0.5 - 0.5, 1.0, 0.25));
    let v = normalize(vec3<f32>(1.0, 0.5 + f32((i / 3888u) % 2u) * 2.0, 3.0) - x);
    let alpha = PARITY_ALPHAS[(i / 7776u) % 5u];
    parity_out[i] = vec4<f32>({diffuse}(light, x, n), {specular}(light, x, n, v, alpha), 0.0, 0.0);
}}
"#
    )
}

/// Rows of [`area_parity_main`]: 5 shininesses × 7776.
pub const AREA_PARITY_ROWS: usize = 5 * 7776;

/// Row `i`'s inputs of [`area_parity_main`] in Rust: (light, x, n, v, α).
pub fn area_parity_inputs(i: u32) -> (usize, glam::Vec3, glam::Vec3, glam::Vec3, f32) {
    use glam::Vec3;
    let x = Vec3::new(((i / 16) % 9) as f32 * 0.5 - 2.0, 0.0, ((i / 144) % 9) as f32 * 0.5 - 2.0);
    let n = Vec3::new(((i / 1296) % 3) as f32 * 0.5 - 0.5, 1.0, 0.25).normalize();
    let v = (Vec3::new(1.0, 0.5 + ((i / 3888) % 2) as f32 * 2.0, 3.0) - x).normalize();
    (i as usize % 16, x, n, v, [0.0, 1.0, 32.0, 1000.0, 10000.0][(i as usize / 7776) % 5])
}

/// Runs [`area_parity_main`] for `functions` (`(array, diffuse, specular)`) over `raw` (an
/// `AreaLightsRaw`'s bytes) and holds every row's two terms to `want` (the Rust twins at the
/// row's [`area_parity_inputs`], and whether the row's light is cut by the horizon) within
/// `abs + rel · |want|` per term. Returns the worst differences relative to `10⁻³ + |want|` and
/// the rows cut.
pub fn check_area_parity(
    raw: &[u8],
    (array, diffuse, specular): (&str, &str, &str),
    bounds: [(f32, f32); 2],
    want: impl Fn(usize, glam::Vec3, glam::Vec3, glam::Vec3, f32) -> ([f32; 2], bool),
) -> ([f32; 2], usize) {
    let rows = AREA_PARITY_ROWS;
    let source = [
        shade::shader::library_source(),
        shade::shader::fragments::AREA.to_owned(),
        area_parity_main(array, diffuse, specular),
    ]
    .join("\n");
    shade::shader::validate("area parity", &source).expect("the area parity harness validates");
    let bytes = run_compute(&source, "area_parity_main", raw, rows, rows * 16);
    let floats: Vec<f32> = bytes.chunks_exact(4).map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])).collect();
    let (mut worst, mut clipped) = ([0.0f32; 2], 0);
    for (i, got) in floats.chunks_exact(4).enumerate() {
        let (k, x, n, v, alpha) = area_parity_inputs(i as u32);
        let (expected, cut) = want(k, x, n, v, alpha);
        clipped += usize::from(cut);
        for c in 0..2 {
            let err = (got[c] - expected[c]).abs();
            worst[c] = worst[c].max(err / (1e-3 + expected[c].abs()));
            let bound = bounds[c].0 + bounds[c].1 * expected[c].abs();
            assert!(err <= bound, "row {i} ({k}, {x}, α {alpha}) term {c}: gpu {}, rust {}", got[c], expected[c]);
        }
    }
    (worst, clipped)
}
