//! Constants shared by the Rust lighting maths and the WGSL shaders.
//!
//! `crate::shader` writes each of these into the WGSL prelude, so the
//! shaders never spell a number of their own.

/// Point or spot lights of one kind a scene may have (a sanity bound: what a frame can hold
/// is the device's, see `shade info`; 100 000 lights render on lavapipe).
pub const MAX_LIGHTS_PER_KIND: u32 = 1 << 20;
/// The storage arrays' smallest capacity for point lights (past it: the next power of two of
/// the scene's count, [`storage_capacity`]).
pub const STORAGE_POINT_LIGHTS: u32 = 4096;
/// The storage arrays' smallest capacity for spot lights.
pub const STORAGE_SPOT_LIGHTS: u32 = 1024;
/// Directional lights a scene may have (always a uniform array).
pub const MAX_DIRECTIONAL_LIGHTS: u32 = 16;
/// Point lights that fit the uniform light array (and an object's light list): scenes within
/// it keep the uniform arrays; past it the lights move to a read-only storage buffer.
pub const UNIFORM_POINT_LIGHTS: u32 = 128;
/// Spot lights that fit the uniform light array (and an object's light list).
pub const UNIFORM_SPOT_LIGHTS: u32 = 64;

/// Capacity of the shadow-view array (the atlas's tiles): one view per narrow spot light,
/// one per cascade of a directional light, six (a cube) per point or wide spot light.
pub const MAX_SHADOW_VIEWS: u32 = 256;
/// Most cascades a directional light's shadow may be split into.
pub const MAX_CASCADES: u32 = 4;
/// Width of the band over which a cascade blends into the next, as a fraction of its
/// half-width: a cascade's slice of the view lies inside `1 − CASCADE_BLEND` of its map.
pub const CASCADE_BLEND: f64 = 0.1;
/// Largest PCF radius in texels (a `(2r+2)²` texel footprint).
pub const MAX_SHADOW_SOFTNESS: u32 = 8;
/// An area light's soft shadow (percentage-closer soft shadows, `lighting::soft_visibility`):
/// the most texels of its map a penumbra's half-width (a rect's along each axis of the map) and
/// the blocker search reach; the views keep that margin.
pub const SOFT_SHADOW_REACH: u32 = 16;
/// The blocker search reads every `SOFT_SHADOW_SEARCH_STEP`-th texel of its square (`17²` taps).
pub const SOFT_SHADOW_SEARCH_STEP: u32 = 2;
/// Smallest shadow-map side in texels.
pub const MIN_SHADOW_RESOLUTION: u32 = 16;
/// Largest shadow-map side in texels.
pub const MAX_SHADOW_RESOLUTION: u32 = 8192;
/// Spot lights with a wider cutoff (degrees) get a cube of six views, as point lights do:
/// one perspective view would spread its texels too thin towards the edge.
pub const SPOT_CUBE_CUTOFF_DEG: f64 = 60.0;
/// How far the shadow lookup moves the shaded point off its surface, along the
/// geometric normal turned to the light, in texels at that point (`normal offset`).
pub const SHADOW_NORMAL_OFFSET: f64 = 1.0;
/// Slope-scaled depth bias: this many texels' worth of the receiver plane's depth slope.
pub const SHADOW_SLOPE_BIAS: f64 = 0.5;
/// Constant depth bias in normalised depth units (2⁻²⁰: f32 rounding of stored and computed depths).
pub const SHADOW_DEPTH_BIAS: f64 = 9.5367431640625e-7;
/// Largest receiver-plane depth slope per texel (a surface seen almost edge-on by the light).
pub const SHADOW_MAX_SLOPE: f64 = 0.25;

/// Rect lights a scene may have (area lights are evaluated at every shaded point, unculled).
pub const MAX_RECT_LIGHTS: u32 = 16;
/// Sphere lights (point lights with a radius) a scene may have, evaluated as rect lights are.
pub const MAX_SPHERE_LIGHTS: u32 = 16;
/// Disc lights a scene may have, evaluated as rect lights are.
pub const MAX_DISC_LIGHTS: u32 = 16;
/// `√(π / (2√2))`: a regular octagon of this circumradius has the area of the unit circle (a
/// sphere light's cap is an octagon for the LTC specular).
pub const OCTAGON_SCALE: f64 = 1.053_907_365_255_405_8;
/// The largest shininess the area lights' LTC tables cover (the viewer's slider's range);
/// past it the last row is used.
pub const LTC_MAX_SHININESS: f64 = 10000.0;
/// Shininess rows of an LTC table (`crate::lighting::ltc`).
pub const LTC_SHININESS_NODES: u32 = 32;
/// View-angle columns of an LTC table.
pub const LTC_VIEW_NODES: u32 = 32;
/// An LTC table's size in 4-vectors as the GPU holds it (two per node).
pub const LTC_VEC4S: u32 = 2 * LTC_SHININESS_NODES * LTC_VIEW_NODES;

/// `atan t ≈ t Σ cₖ t²ᵏ` on `[0, 1]` (odd degree 15, `c₀ = 1` so small angles keep their relative
/// precision): within 5.0e-8 rad (2.5e-7 relative) of `atan`, below an `f32` ulp of angles near 1.
/// Fitted by iteratively reweighted least squares on Chebyshev nodes; what the area lights'
/// edge angles use on both twins (the GPU's own `atan2` costs several times more on lavapipe).
pub const ATAN_POLY: [f64; 8] = [
    1.0,
    -3.3331659205e-01,
    1.9962706795e-01,
    -1.3976598326e-01,
    9.7942787998e-02,
    -5.7774212621e-02,
    2.3040573143e-02,
    -4.3555269538e-03,
];

/// Lower bound on `d²` (length²) in the inverse-square falloff, so a light at
/// the shaded point gives a large but finite value.
pub const MIN_DIST_SQ: f64 = 1e-12;
/// Squared length below which a vector is treated as zero when normalising.
pub const MIN_VEC_LEN_SQ: f64 = 1e-30;

/// Largest outgoing radiance: the largest finite `f16`, so every float target stores it.
pub const MAX_RADIANCE: f64 = 65504.0;

/// The storage arrays' capacity for `n` lights of a kind whose smallest capacity is `floor`:
/// the next power of two of `n`, at least `floor` (so scenes within the floor keep one layout).
pub fn storage_capacity(n: u32, floor: u32) -> u32 {
    n.max(1).next_power_of_two().max(floor)
}

/// Every constant above as `(name, WGSL type, value)`, for the WGSL prelude.
pub fn wgsl_constants() -> Vec<(&'static str, &'static str, String)> {
    vec![
        ("MAX_DIRECTIONAL_LIGHTS", "u32", format!("{MAX_DIRECTIONAL_LIGHTS}u")),
        ("UNIFORM_POINT_LIGHTS", "u32", format!("{UNIFORM_POINT_LIGHTS}u")),
        ("UNIFORM_SPOT_LIGHTS", "u32", format!("{UNIFORM_SPOT_LIGHTS}u")),
        ("POINT_LIST_VEC4S", "u32", format!("{}u", UNIFORM_POINT_LIGHTS / 4)),
        ("SPOT_LIST_VEC4S", "u32", format!("{}u", UNIFORM_SPOT_LIGHTS / 4)),
        ("MAX_RECT_LIGHTS", "u32", format!("{MAX_RECT_LIGHTS}u")),
        ("MAX_SPHERE_LIGHTS", "u32", format!("{MAX_SPHERE_LIGHTS}u")),
        ("MAX_DISC_LIGHTS", "u32", format!("{MAX_DISC_LIGHTS}u")),
        ("OCTAGON_SCALE", "f32", format!("{OCTAGON_SCALE:?}")),
        ("LTC_MAX_SHININESS", "f32", format!("{LTC_MAX_SHININESS:?}")),
        ("LTC_SHININESS_NODES", "u32", format!("{LTC_SHININESS_NODES}u")),
        ("LTC_VIEW_NODES", "u32", format!("{LTC_VIEW_NODES}u")),
        ("LTC_VEC4S", "u32", format!("{}u", LTC_VEC4S)),
        ("MAX_SHADOW_VIEWS", "u32", format!("{MAX_SHADOW_VIEWS}u")),
        ("CASCADE_BLEND", "f32", format!("{CASCADE_BLEND:?}")),
        ("SHADOW_NORMAL_OFFSET", "f32", format!("{SHADOW_NORMAL_OFFSET:?}")),
        ("SHADOW_SLOPE_BIAS", "f32", format!("{SHADOW_SLOPE_BIAS:?}")),
        ("SHADOW_DEPTH_BIAS", "f32", format!("{SHADOW_DEPTH_BIAS:e}")),
        ("SHADOW_MAX_SLOPE", "f32", format!("{SHADOW_MAX_SLOPE:?}")),
        ("SOFT_SHADOW_REACH", "u32", format!("{SOFT_SHADOW_REACH}u")),
        ("SOFT_SHADOW_SEARCH_STEP", "u32", format!("{SOFT_SHADOW_SEARCH_STEP}u")),
        ("MIN_DIST_SQ", "f32", format!("{MIN_DIST_SQ:e}")),
        ("MIN_VEC_LEN_SQ", "f32", format!("{MIN_VEC_LEN_SQ:e}")),
        ("MAX_RADIANCE", "f32", format!("{MAX_RADIANCE:?}")),
        ("PI", "f32", format!("{:?}", std::f64::consts::PI)),
        ("ATAN_POLY", "array<f32, 8>", {
            let c: Vec<String> = ATAN_POLY.iter().map(|c| format!("{c:?}")).collect();
            format!("array<f32, 8>({})", c.join(", "))
        }),
    ]
}
