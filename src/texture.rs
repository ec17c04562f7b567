//! Textures: 8-bit sRGB RGBA images with their mip chain, and the sampler that reads them.
//!
//! One definition serves both backends: the GPU uploads [`Texture::levels`] as
//! `Rgba8UnormSrgb` (every level from here, so both sides filter the same texels) and
//! samples with the matching [`Sampler`]; the CPU reference calls [`Texture::sample`],
//! which follows the Vulkan sampling rules (sRGB decode before filtering, texel centres
//! at half-integers, `λ = ½ log₂ ρ²` with `ρ` the larger screen-space footprint).
//!
//! The logarithm is the piecewise-linear one lavapipe (llvmpipe) computes —
//! `log₂(2ᵉ m) ≈ e + m − 1` for `m ∈ [1, 2)`, exact at powers of two and at most 0.086
//! below the true value (0.043 levels of λ), inside the LOD precision Vulkan allows —
//! so trilinear blends match the GPU the tests run on; measured against the true
//! logarithm, lavapipe's blends differ by up to 4 steps in 8 bits.

use crate::error::{Error, Result};
use crate::output::{encode_srgb8, srgb_to_linear};
use glam::{Vec2, Vec4};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Largest texture side accepted (texels).
pub const MAX_TEXTURE_SIDE: u32 = 8192;
/// Largest decoded image accepted (bytes): a guard against decompression bombs.
pub const MAX_TEXTURE_BYTES: u64 = 512 << 20;

/// One mip level: `width × height` texels, row-major from the top row; RGB in sRGB, alpha linear.
#[derive(Clone, Debug, PartialEq)]
pub struct Level {
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// RGBA8 texels.
    pub texels: Vec<[u8; 4]>,
}

/// An sRGB colour texture with its full mip chain (box-filtered in linear light).
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    /// A name for messages (file name or glTF image index).
    pub name: String,
    /// The image file it was read from, if any (written back when a scene is saved).
    pub source: Option<PathBuf>,
    /// Level 0 (full size) first, down to 1×1.
    pub levels: Vec<Level>,
}

/// How coordinates outside [0, 1] wrap.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// Tile: `i mod w`.
    #[default]
    Repeat,
    /// Tile, every other copy mirrored.
    MirroredRepeat,
    /// Clamp to the edge texel.
    ClampToEdge,
}

/// Texel filter.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Filter {
    /// The nearest texel.
    Nearest,
    /// Bilinear between the four nearest texels.
    #[default]
    Linear,
}

/// How a texture is read: wrap per axis, filters, and whether mip levels are used.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Sampler {
    /// Wrap along u (texture x).
    pub wrap_u: Wrap,
    /// Wrap along v (texture y, downwards).
    pub wrap_v: Wrap,
    /// Filter when magnified (`λ ≤ 0`).
    pub mag: Filter,
    /// Filter when minified (`λ > 0`).
    pub min: Filter,
    /// Filter between mip levels; `None` reads level 0 only.
    pub mipmap: Option<Filter>,
}

impl Default for Sampler {
    /// Repeat, trilinear.
    fn default() -> Self {
        Self {
            wrap_u: Wrap::Repeat,
            wrap_v: Wrap::Repeat,
            mag: Filter::Linear,
            min: Filter::Linear,
            mipmap: Some(Filter::Linear),
        }
    }
}

/// A texture with the sampler that reads it.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureMap {
    /// The image.
    pub texture: Arc<Texture>,
    /// How it is sampled.
    pub sampler: Sampler,
}

/// 8-bit sRGB code → linear value, by the IEC 61966-2-1 definition.
fn decode_table() -> &'static [f32; 256] {
    static TABLE: std::sync::OnceLock<[f32; 256]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(|k| srgb_to_linear(k as f64 / 255.0) as f32))
}

/// A texel as linear RGBA.
fn decode(t: [u8; 4]) -> Vec4 {
    let d = decode_table();
    Vec4::new(d[t[0] as usize], d[t[1] as usize], d[t[2] as usize], t[3] as f32 / 255.0)
}

/// A texel from linear RGBA (RGB sRGB-encoded, alpha rounded linearly).
fn encode(c: Vec4) -> [u8; 4] {
    [encode_srgb8(c.x), encode_srgb8(c.y), encode_srgb8(c.z), (c.w.clamp(0.0, 1.0) * 255.0).round() as u8]
}

impl Level {
    fn texel(&self, x: u32, y: u32) -> Vec4 {
        decode(self.texels[(y * self.width + x) as usize])
    }

    /// The next level down: each texel the mean, in linear light, of a 2×2 block
    /// (the last row or column of an odd side is folded into its neighbour block).
    fn halve(&self) -> Level {
        let (w, h) = ((self.width / 2).max(1), (self.height / 2).max(1));
        let mut texels = Vec::with_capacity((w * h) as usize);
        for y in 0..h {
            for x in 0..w {
                let xs = (2 * x).min(self.width - 1)
                    ..=(2 * x + 1 + (x == w - 1) as u32 * (self.width % 2)).min(self.width - 1);
                let ys = (2 * y).min(self.height - 1)
                    ..=(2 * y + 1 + (y == h - 1) as u32 * (self.height % 2)).min(self.height - 1);
                let (mut sum, mut n) = (Vec4::ZERO, 0.0);
                for yy in ys {
                    for xx in xs.clone() {
                        sum += self.texel(xx, yy);
                        n += 1.0;
                    }
                }
                texels.push(encode(sum / n));
            }
        }
        Level { width: w, height: h, texels }
    }
}

impl Texture {
    /// A texture from RGBA8 texels (RGB sRGB-encoded), with its mip chain built.
    pub fn from_rgba8(name: impl Into<String>, width: u32, height: u32, texels: Vec<[u8; 4]>) -> Result<Self> {
        let name = name.into();
        if width == 0 || height == 0 || width > MAX_TEXTURE_SIDE || height > MAX_TEXTURE_SIDE {
            return Err(Error::Image {
                path: PathBuf::from(&name),
                message: format!("a {width}x{height} texture is outside 1..={MAX_TEXTURE_SIDE} texels a side"),
            });
        }
        if texels.len() != (width * height) as usize {
            return Err(Error::Image {
                path: PathBuf::from(&name),
                message: format!("{} texels given for a {width}x{height} texture", texels.len()),
            });
        }
        let mut levels = vec![Level { width, height, texels }];
        while let Some(last) = levels.last().filter(|l| l.width > 1 || l.height > 1) {
            let next = last.halve();
            levels.push(next);
        }
        Ok(Self { name, source: None, levels })
    }

    /// A 1×1 opaque white texture: the neutral map.
    pub fn white() -> Self {
        Self { name: "white".into(), source: None, levels: vec![Level { width: 1, height: 1, texels: vec![[255; 4]] }] }
    }

    /// Decodes an encoded image (PNG, JPEG, …) with size limits checked before decoding.
    pub fn decode(name: impl Into<String>, bytes: &[u8]) -> Result<Self> {
        let name = name.into();
        let fail = |message: String| Error::Image { path: PathBuf::from(&name), message };
        let mut reader = image::ImageReader::new(std::io::Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| fail(format!("cannot read the image: {e}")))?;
        let mut limits = image::Limits::default();
        limits.max_image_width = Some(MAX_TEXTURE_SIDE);
        limits.max_image_height = Some(MAX_TEXTURE_SIDE);
        limits.max_alloc = Some(MAX_TEXTURE_BYTES);
        reader.limits(limits);
        let image = reader.decode().map_err(|e| fail(format!("cannot decode the image: {e}")))?;
        let rgba = image.to_rgba8();
        let (w, h) = rgba.dimensions();
        let texels = rgba.pixels().map(|p| p.0).collect();
        Self::from_rgba8(name, w, h, texels)
    }

    /// Reads (regular files of at most [`MAX_TEXTURE_BYTES`]) and decodes an image file.
    pub fn load(path: &Path) -> Result<Self> {
        let bytes = crate::input::read_bounded(path, MAX_TEXTURE_BYTES).map_err(|e| match e {
            crate::input::ReadError::Io(source) => Error::Io { path: path.to_owned(), source },
            other => Error::Image { path: path.to_owned(), message: other.to_string() },
        })?;
        let mut texture = Self::decode(path.display().to_string(), &bytes)?;
        texture.source = Some(path.to_owned());
        Ok(texture)
    }

    /// Width and height of level 0.
    pub fn size(&self) -> (u32, u32) {
        (self.levels[0].width, self.levels[0].height)
    }

    /// Bytes the GPU holds for it, every level included.
    pub fn gpu_bytes(&self) -> u64 {
        self.levels.iter().map(|l| l.texels.len() as u64 * 4).sum()
    }

    /// Linear RGBA at `uv` (texture space, v down), with the screen-space derivatives of
    /// `uv` along x and y choosing the level of detail — what the GPU's sampler returns.
    pub fn sample(&self, sampler: &Sampler, uv: Vec2, ddx: Vec2, ddy: Vec2) -> Vec4 {
        let (w, h) = self.size();
        let scale = Vec2::new(w as f32, h as f32);
        let rho_sq = (ddx * scale).length_squared().max((ddy * scale).length_squared());
        let lambda = 0.5 * log2_linear(rho_sq);
        if !(lambda > 0.0) {
            return self.filter(0, sampler.mag, sampler, uv);
        }
        let top = (self.levels.len() - 1) as f32;
        match sampler.mipmap {
            None => self.filter(0, sampler.min, sampler, uv),
            Some(Filter::Nearest) => {
                // Vulkan: d = ⌈λ + ½⌉ − 1, clamped to the chain.
                let d = ((lambda + 0.5).ceil() - 1.0).clamp(0.0, top);
                self.filter(d as usize, sampler.min, sampler, uv)
            }
            Some(Filter::Linear) => {
                let l = lambda.min(top);
                let d = l.floor();
                let a = self.filter(d as usize, sampler.min, sampler, uv);
                if d >= top {
                    return a;
                }
                a.lerp(self.filter(d as usize + 1, sampler.min, sampler, uv), l - d)
            }
        }
    }

    /// One level read with one filter.
    fn filter(&self, level: usize, filter: Filter, sampler: &Sampler, uv: Vec2) -> Vec4 {
        let l = &self.levels[level];
        let (x, y) = (uv.x * l.width as f32, uv.y * l.height as f32);
        let at = |i: i64, j: i64| l.texel(wrap(i, l.width, sampler.wrap_u), wrap(j, l.height, sampler.wrap_v));
        match filter {
            Filter::Nearest => at(x.floor() as i64, y.floor() as i64),
            Filter::Linear => {
                let (x, y) = (x - 0.5, y - 0.5);
                let (i, j) = (x.floor(), y.floor());
                let (a, b) = (x - i, y - j);
                let (i, j) = (i as i64, j as i64);
                let top = at(i, j).lerp(at(i + 1, j), a);
                let bottom = at(i, j + 1).lerp(at(i + 1, j + 1), a);
                top.lerp(bottom, b)
            }
        }
    }
}

/// `log₂ x` linearly interpolated between powers of two: `e + m − 1` for `x = 2ᵉ m`,
/// `m ∈ [1, 2)`; −∞ for zero (and subnormals), NaN stays NaN.
pub fn log2_linear(x: f32) -> f32 {
    if !(x >= f32::MIN_POSITIVE) || x.is_infinite() {
        return if x.is_nan() {
            x
        } else if x > 0.0 {
            f32::INFINITY
        } else {
            f32::NEG_INFINITY
        };
    }
    let bits = x.to_bits();
    let e = ((bits >> 23) & 0xff) as i32 - 127;
    let m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    e as f32 + (m - 1.0)
}

/// Texel index `i` wrapped into `0..n`.
fn wrap(i: i64, n: u32, mode: Wrap) -> u32 {
    let n = n as i64;
    let k = match mode {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::MirroredRepeat => {
            let t = i.rem_euclid(2 * n);
            if t >= n { 2 * n - 1 - t } else { t }
        }
        Wrap::ClampToEdge => i.clamp(0, n - 1),
    };
    k as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn checker(n: u32) -> Texture {
        let texels = (0..n * n)
            .map(|i| if (i % n + i / n).is_multiple_of(2) { [255, 255, 255, 255] } else { [0, 0, 0, 255] })
            .collect();
        Texture::from_rgba8("checker", n, n, texels).unwrap()
    }

    #[test]
    fn mip_chain_averages_in_linear_light() {
        let t = checker(4);
        assert_eq!(t.levels.iter().map(|l| (l.width, l.height)).collect::<Vec<_>>(), [(4, 4), (2, 2), (1, 1)]);
        // Half white, half black in linear light is 0.5 linear = sRGB code 188.
        assert_eq!(t.levels[2].texels[0], [188, 188, 188, 255]);
    }

    #[test]
    fn odd_sides_fold_the_last_texels_in() {
        let t = Texture::from_rgba8("odd", 3, 1, vec![[0, 0, 0, 0], [0, 0, 0, 0], [255, 255, 255, 255]]).unwrap();
        assert_eq!((t.levels[1].width, t.levels[1].height), (1, 1));
        assert_eq!(t.levels[1].texels[0][3], 85, "three texels averaged");
    }

    #[test]
    fn texel_centres_are_exact_and_wrap_follows_the_mode() {
        let t = checker(2);
        let s = Sampler::default();
        let zero = Vec2::ZERO;
        assert_eq!(t.sample(&s, Vec2::new(0.25, 0.25), zero, zero), Vec4::ONE);
        assert_eq!(t.sample(&s, Vec2::new(0.75, 0.25), zero, zero), Vec4::new(0.0, 0.0, 0.0, 1.0));
        assert_eq!(t.sample(&s, Vec2::new(1.25, 0.25), zero, zero), Vec4::ONE, "repeat");
        let clamp = Sampler { wrap_u: Wrap::ClampToEdge, ..s };
        assert_eq!(t.sample(&clamp, Vec2::new(1.25, 0.25), zero, zero), Vec4::new(0.0, 0.0, 0.0, 1.0));
        let mirror = Sampler { wrap_u: Wrap::MirroredRepeat, ..s };
        assert_eq!(t.sample(&mirror, Vec2::new(1.25, 0.25), zero, zero), Vec4::new(0.0, 0.0, 0.0, 1.0));
        assert_eq!(wrap(-1, 4, Wrap::MirroredRepeat), 0);
        assert_eq!(wrap(-1, 4, Wrap::Repeat), 3);
    }

    #[test]
    fn minification_blends_towards_the_mean() {
        let t = checker(64);
        let s = Sampler::default();
        let far = Vec2::splat(1.0); // one screen pixel spans the whole texture: the 1×1 level
        let c = t.sample(&s, Vec2::splat(0.3), Vec2::new(far.x, 0.0), Vec2::new(0.0, far.y));
        assert!((c.x - 0.5).abs() < 0.01, "{c}");
    }

    #[test]
    fn the_linear_log2_is_exact_at_powers_of_two_and_close_between() {
        for e in -20..20 {
            assert_eq!(log2_linear(2f32.powi(e)), e as f32);
        }
        let worst = (1..1000).map(|k| 1.0 + k as f32 / 1000.0).map(|x| x.log2() - log2_linear(x)).fold(0.0, f32::max);
        assert!((0.085..0.087).contains(&worst), "{worst}");
        assert_eq!(log2_linear(0.0), f32::NEG_INFINITY);
        assert!(log2_linear(f32::NAN).is_nan());
    }

    #[test]
    fn absurd_sizes_are_refused() {
        let e = Texture::from_rgba8("big", MAX_TEXTURE_SIDE + 1, 1, vec![]).unwrap_err();
        assert_eq!(e.to_string(), "big: a 8193x1 texture is outside 1..=8192 texels a side");
        let e = Texture::decode("junk.png", b"\x89PNG\r\n\x1a\nnot really").unwrap_err();
        assert!(e.to_string().starts_with("junk.png: cannot decode the image"), "{e}");
    }
}
