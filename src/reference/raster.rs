//! CPU rasteriser mirroring the GPU pipeline: the same vertex transform, near/far
//! clipping, vertices snapped to the 1/256-pixel grid, exact integer edge tests
//! with the top-left fill rule at pixel centres (or the standard 4× MSAA
//! positions), perspective-correct interpolation, a `Less` depth test, shading once
//! per pixel at its centre, and a box resolve. Shading goes through
//! [`crate::lighting`] in `f64` (default) or `f32`. Textures are read through
//! [`crate::texture::Texture::sample`] with the level of detail from the pixel quad's
//! differences (coarse derivatives, as the GPU's), masked fragments are discarded,
//! single-sided materials cull back faces, and blended objects are composited in the
//! GPU's draw order ([`crate::gpu::draw_order`]) with `c = α c_src + (1 − α) c_dst`.

use super::raycast::sample_positions;
use super::shadow::ShadowMaps;
use crate::geometry::CpuMesh;
use crate::gpu::{draw_order, light_lists, object_mesh};
use crate::lighting::LightRef;
use crate::lighting::{f32 as lit32, f64 as lit64};
use crate::output::Frame;
use crate::scene::Scene;
use crate::scene::Shading;
use crate::scene::{AlphaMode, NamedMaterial};
use glam::{DMat4, DVec2, DVec3, DVec4, Vec2};
use rayon::prelude::*;

/// Sub-pixel precision of vertex positions: 8 bits, as lavapipe and most GPUs.
const SUBPIXEL: f64 = 256.0;
/// Rows per parallel band.
const BAND: u32 = 8;

/// Arithmetic the shading is evaluated in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    /// `f64` throughout: the reference.
    #[default]
    F64,
    /// `f32` lighting, as the GPU computes it.
    F32,
}

/// One post-transform vertex: clip position and the attributes the fragment stage reads.
#[derive(Clone, Copy, Debug)]
struct ClipVertex {
    clip: DVec4,
    world: DVec3,
    normal: DVec3,
    /// Per-vertex radiance (Gouraud shading only).
    color: DVec3,
    uv: DVec2,
    /// Vertex colour (white without).
    tint: DVec4,
}

impl ClipVertex {
    fn lerp(a: &Self, b: &Self, t: f64) -> Self {
        Self {
            clip: a.clip.lerp(b.clip, t),
            world: a.world.lerp(b.world, t),
            normal: a.normal.lerp(b.normal, t),
            color: a.color.lerp(b.color, t),
            uv: a.uv.lerp(b.uv, t),
            tint: a.tint.lerp(b.tint, t),
        }
    }
}

/// A triangle in screen space, ready for edge tests.
struct ScreenTriangle {
    /// Vertices on the fixed-point grid, ordered so edge functions are positive inside.
    fixed: [(i64, i64); 3],
    /// Matching `(1/w, z_ndc)` and attributes per vertex.
    inv_w: [f64; 3],
    depth: [f64; 3],
    world: [DVec3; 3],
    normal: [DVec3; 3],
    color: [DVec3; 3],
    uv: [DVec2; 3],
    tint: [DVec4; 3],
    /// Unit normal of the triangle's world-space plane (the GPU's `cross(dpdx, dpdy)`), for shadow lookups.
    plane: DVec3,
    gouraud: bool,
    /// Blended over the frame (no depth write).
    blend: bool,
    /// A ray-cast sphere's proxy: fragments intersect the sphere and carry their own depth.
    raycast: bool,
    /// Twice the signed area in fixed-point units (> 0).
    area: i64,
    /// Counter-clockwise in normalised device coordinates (y up).
    front: bool,
    object: usize,
    /// Pixel bounds (inclusive).
    min: (i64, i64),
    max: (i64, i64),
}

/// Clips a triangle against `0 ≤ z ≤ w` (the near and far planes in wgpu's clip space).
fn clip_polygon(tri: [ClipVertex; 3]) -> Vec<ClipVertex> {
    let mut poly = tri.to_vec();
    let planes: [fn(&DVec4) -> f64; 2] = [|c| c.z, |c| c.w - c.z];
    for plane in planes {
        let mut out = Vec::with_capacity(poly.len() + 1);
        for i in 0..poly.len() {
            let (a, b) = (&poly[i], &poly[(i + 1) % poly.len()]);
            let (da, db) = (plane(&a.clip), plane(&b.clip));
            if da >= 0.0 {
                out.push(*a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                out.push(ClipVertex::lerp(a, b, da / (da - db)));
            }
        }
        poly = out;
        if poly.len() < 3 {
            return Vec::new();
        }
    }
    poly
}

fn edge(a: (i64, i64), b: (i64, i64), p: (i64, i64)) -> i64 {
    (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0)
}

/// Top-left rule in y-down screen space for a triangle with positive edge functions inside.
fn is_top_left(a: (i64, i64), b: (i64, i64)) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    (dy == 0 && dx > 0) || dy < 0
}

/// How an object's triangles are drawn.
#[derive(Clone, Copy)]
struct DrawMode {
    gouraud: bool,
    blend: bool,
    cull_back: bool,
    /// Ray-cast sphere proxy: drawn by its back faces.
    raycast: bool,
}

fn screen_triangle(
    v: [ClipVertex; 3],
    width: u32,
    height: u32,
    object: usize,
    mode: DrawMode,
) -> Option<ScreenTriangle> {
    let ndc = v.map(|c| c.clip.truncate() / c.clip.w);
    let fixed = ndc.map(|p| {
        let x = (p.x + 1.0) * 0.5 * width as f64;
        let y = (1.0 - p.y) * 0.5 * height as f64;
        ((x * SUBPIXEL).round() as i64, (y * SUBPIXEL).round() as i64)
    });
    let area = edge(fixed[0], fixed[1], fixed[2]);
    if area == 0 {
        return None;
    }
    // Positive area in y-down screen space is clockwise on screen, i.e. clockwise in NDC.
    let front = area < 0;
    if (mode.cull_back && !front) || (mode.raycast && front) {
        return None;
    }
    let order = if area > 0 { [0, 1, 2] } else { [0, 2, 1] };
    let pick = |i: usize| order[i];
    let fixed = [fixed[pick(0)], fixed[pick(1)], fixed[pick(2)]];
    let xs = fixed.map(|p| p.0);
    let ys = fixed.map(|p| p.1);
    let s = SUBPIXEL as i64;
    let min = (xs.iter().min()?.div_euclid(s).max(0), ys.iter().min()?.div_euclid(s).max(0));
    let max =
        (xs.iter().max()?.div_euclid(s).min(width as i64 - 1), ys.iter().max()?.div_euclid(s).min(height as i64 - 1));
    Some(ScreenTriangle {
        fixed,
        inv_w: order.map(|i| 1.0 / v[i].clip.w),
        depth: order.map(|i| ndc[i].z),
        world: order.map(|i| v[i].world),
        normal: order.map(|i| v[i].normal),
        color: order.map(|i| v[i].color),
        uv: order.map(|i| v[i].uv),
        tint: order.map(|i| v[i].tint),
        plane: lit64::normalize_or((v[1].world - v[0].world).cross(v[2].world - v[0].world), DVec3::Z),
        gouraud: mode.gouraud,
        blend: mode.blend,
        raycast: mode.raycast,
        area: area.abs(),
        front,
        object,
        min,
        max,
    })
}

/// What shading a fragment or vertex needs: the scene, each object's lights, the shadow
/// maps and the arithmetic.
struct Shader<'a> {
    scene: &'a Scene,
    lights: &'a [Lights],
    shadows: &'a ShadowMaps,
    precision: Precision,
}

impl Shader<'_> {
    /// Radiance at `world` with interpolated normal `normal` and geometric normal `plane`
    /// (for shadow lookups), the normal turned towards the viewer unless `front` says which
    /// side is seen (per-pixel) — the fragment and Gouraud vertex stages of the GPU shader,
    /// in the chosen precision (shadow visibility is looked up in `f64`).
    fn shade_at(
        &self,
        object: usize,
        material: &lit64::Material,
        (world, normal, plane): (DVec3, DVec3, DVec3),
        front: Option<bool>,
    ) -> DVec3 {
        let (eye, blinn) = (self.scene.camera.eye, self.scene.blinn());
        let lights = &self.lights[object];
        let visibility = |n: DVec3, light: LightRef, l: DVec3, radiance: DVec3| {
            let incident = lit64::Incident { l, radiance };
            self.shadows.visibility(&self.lights[object].all, lights.original(light), world, (n, plane), &incident)
        };
        match self.precision {
            Precision::F64 => {
                let v = lit64::normalize_or(eye - world, DVec3::Z);
                let n = lit64::normalize_or(normal, v);
                let flip = front.map_or(n.dot(v) < 0.0, |f| !f);
                let n = if flip { -n } else { n };
                lit64::shade_visible(material, &lights.f64, world, n, v, blinn, |light, i| {
                    visibility(n, light, i.l, i.radiance)
                })
            }
            Precision::F32 => {
                let (w32, normal) = (world.as_vec3(), normal.as_vec3());
                let v = lit32::normalize_or(eye.as_vec3() - w32, glam::Vec3::Z);
                let n = lit32::normalize_or(normal, v);
                let flip = front.map_or(n.dot(v) < 0.0, |f| !f);
                let n = if flip { -n } else { n };
                let m = material.to_f32();
                lit32::shade_visible(&m, &lights.f32, w32, n, v, blinn, |light, i| {
                    visibility(n.as_dvec3(), light, i.l.as_dvec3(), i.radiance.as_dvec3()) as f32
                })
                .as_dvec3()
            }
        }
    }
}

/// Whether a Gouraud surface of this material is textured: its emission is then added per
/// fragment (times the emissive texture), not per vertex.
fn textured_gouraud(named: &NamedMaterial) -> bool {
    named.maps.base_color.is_some() || named.maps.emissive.is_some()
}

/// `m` with `R_d` and `R_a` multiplied by `rgb` (a texel or vertex colour).
fn tinted(m: &lit64::Material, rgb: DVec3) -> lit64::Material {
    lit64::Material { diffuse: m.diffuse * rgb, ambient: m.ambient * rgb, ..*m }
}

/// Every object's triangles, transformed, clipped and set up for rasterisation, in draw order.
fn setup(shader: &Shader<'_>, meshes: &[CpuMesh]) -> Vec<ScreenTriangle> {
    let scene = shader.scene;
    let (w, h) = (scene.output.width, scene.output.height);
    let view_proj = scene.camera.view_projection(w, h);
    let mut out = Vec::new();
    for index in draw_order(scene, meshes) {
        let (object, mesh) = (&scene.objects[index], &meshes[index]);
        let named = &scene.materials[object.material];
        let mode = DrawMode {
            gouraud: object.shading == Shading::Gouraud,
            blend: named.blends(),
            cull_back: !named.double_sided,
            raycast: object.shading == Shading::Raycast,
        };
        let model: DMat4 = object.transform.matrix();
        let normal_matrix = object.transform.normal_matrix();
        let vertices: Vec<ClipVertex> = (0..mesh.positions.len())
            .map(|i| {
                let world = model.transform_point3(mesh.positions[i].as_dvec3());
                let normal = normal_matrix * mesh.normals[i].as_dvec3();
                let tint = mesh.color(i).as_dvec4();
                let color = if mode.gouraud {
                    let mut material = tinted(&named.material, tint.truncate());
                    // Textured Gouraud surfaces add emission per fragment (as the GPU's).
                    if textured_gouraud(named) {
                        material.emissive = DVec3::ZERO;
                    }
                    // Per vertex, the vertex normal stands for the plane (as on the GPU).
                    shader.shade_at(index, &material, (world, normal, normal), None)
                } else {
                    DVec3::ZERO
                };
                let uv = mesh.uv(i).as_dvec2();
                ClipVertex { clip: view_proj * world.extend(1.0), world, normal, color, uv, tint }
            })
            .collect();
        for tri in mesh.indices.chunks_exact(3) {
            let poly = clip_polygon([0, 1, 2].map(|k| vertices[tri[k] as usize]));
            for k in 1..poly.len().saturating_sub(1) {
                out.extend(screen_triangle([poly[0], poly[k], poly[k + 1]], w, h, index, mode));
            }
        }
    }
    out
}

/// Perspective-correct weights from screen-space barycentrics.
fn perspective_weights(t: &ScreenTriangle, b: [f64; 3]) -> [f64; 3] {
    let q = [b[0] * t.inv_w[0], b[1] * t.inv_w[1], b[2] * t.inv_w[2]];
    let sum = q[0] + q[1] + q[2];
    q.map(|x| x / sum)
}

/// Screen-space barycentrics of the fixed-point point `p` (may be outside the triangle).
fn barycentrics(t: &ScreenTriangle, p: (i64, i64)) -> [f64; 3] {
    let [a, b, c] = t.fixed;
    let area = t.area as f64;
    [edge(b, c, p) as f64 / area, edge(c, a, p) as f64 / area, edge(a, b, p) as f64 / area]
}

fn covers(t: &ScreenTriangle, p: (i64, i64)) -> bool {
    let [a, b, c] = t.fixed;
    [(b, c), (c, a), (a, b)].iter().all(|&(u, v)| {
        let e = edge(u, v, p);
        e > 0 || (e == 0 && is_top_left(u, v))
    })
}

/// Perspective-correct texture coordinates of `t` at the centre of pixel `(x, y)`
/// (extrapolated outside the triangle, as the GPU's helper lanes are), in `f32`.
fn uv_at(t: &ScreenTriangle, x: i64, y: i64) -> Vec2 {
    let s = SUBPIXEL as i64;
    let w = perspective_weights(t, barycentrics(t, (x * s + s / 2, y * s + s / 2)));
    (t.uv[0] * w[0] + t.uv[1] * w[1] + t.uv[2] * w[2]).as_vec2()
}

/// Where pixel `(x, y)` reads textures: the coordinates at its centre and their
/// screen-space derivatives from its 2×2 quad's coarse differences (top-left to
/// top-right and to bottom-left), as the GPU's.
#[derive(Clone, Copy)]
struct Footprint {
    uv: Vec2,
    ddx: Vec2,
    ddy: Vec2,
}

impl Footprint {
    fn at(t: &ScreenTriangle, x: i64, y: i64) -> Self {
        let (qx, qy) = (x - x.rem_euclid(2), y - y.rem_euclid(2));
        let origin = uv_at(t, qx, qy);
        Self { uv: uv_at(t, x, y), ddx: uv_at(t, qx + 1, qy) - origin, ddy: uv_at(t, qx, qy + 1) - origin }
    }

    /// `map` read here, linear RGBA.
    fn sample(&self, map: &crate::texture::TextureMap) -> DVec4 {
        map.texture.sample(&map.sampler, self.uv, self.ddx, self.ddy).as_dvec4()
    }
}

/// Shades the fragment of `t` at pixel `(x, y)` (barycentrics `b` at its centre):
/// RGBA, or `None` where an alpha mask discards it.
fn shade_fragment(shader: &Shader<'_>, t: &ScreenTriangle, (x, y): (i64, i64), b: [f64; 3]) -> Option<[f32; 4]> {
    let scene = shader.scene;
    let wts = perspective_weights(t, b);
    let mix = |a: &[DVec3; 3]| a[0] * wts[0] + a[1] * wts[1] + a[2] * wts[2];
    let named: &NamedMaterial = &scene.materials[scene.objects[t.object].material];
    let tint = t.tint[0] * wts[0] + t.tint[1] * wts[1] + t.tint[2] * wts[2];
    // One footprint serves every map the material has.
    let footprint = (named.maps.base_color.is_some() || named.maps.emissive.is_some()).then(|| Footprint::at(t, x, y));
    let read = |map: &Option<crate::texture::TextureMap>| map.as_ref().zip(footprint).map(|(m, f)| f.sample(m));
    let base = read(&named.maps.base_color).unwrap_or(DVec4::ONE);
    let alpha = surface_alpha(named, base.w, tint.w)?;
    let alpha = if named.blends() { alpha } else { 1.0 };
    let c = if t.gouraud {
        let emission = if textured_gouraud(named) {
            let e = named.material.emissive.as_vec3();
            read(&named.maps.emissive).map_or(e, |t| e * t.truncate().as_vec3())
        } else {
            glam::Vec3::ZERO
        };
        // In f32 as the GPU's fragment stage: interpolated colour × base texel + emission.
        ((mix(&t.color).as_vec3() * base.truncate().as_vec3()) + emission).as_dvec3()
    } else {
        let mut m = tinted(&tinted(&named.material, base.truncate()), tint.truncate());
        if let Some(e) = read(&named.maps.emissive) {
            m.emissive *= e.truncate();
        }
        shader.shade_at(t.object, &m, (mix(&t.world), mix(&t.normal), t.plane), Some(t.front))
    };
    Some([c.x as f32, c.y as f32, c.z as f32, alpha])
}

/// A fragment's alpha, opacity × texture alpha × vertex alpha in f32 (the GPU's order), or
/// `None` where the material's alpha mask discards it.
fn surface_alpha(named: &NamedMaterial, texture_alpha: f64, vertex_alpha: f64) -> Option<f32> {
    let alpha = (named.opacity as f32 * texture_alpha as f32) * vertex_alpha as f32;
    match named.alpha {
        AlphaMode::Mask { cutoff } if alpha < cutoff as f32 => None,
        _ => Some(alpha),
    }
}

/// Whether a masked caster's surface covers texel `(x, y)` of `t` (barycentrics `b` at its
/// centre), as the shadow pass's fragment stage decides: its alpha reaches the cutoff.
fn caster_covers(named: &NamedMaterial, t: &ScreenTriangle, (x, y): (i64, i64), b: [f64; 3]) -> bool {
    let w = perspective_weights(t, b);
    let tint = t.tint[0] * w[0] + t.tint[1] * w[1] + t.tint[2] * w[2];
    let base = named.maps.base_color.as_ref().map_or(DVec4::ONE, |m| Footprint::at(t, x, y).sample(m));
    surface_alpha(named, base.w, tint.w).is_some()
}

/// `src` over `dst` in f32, as the GPU's blender: `c = α c_src + (1 − α) c_dst`,
/// `α_out = α + (1 − α) α_dst`.
fn blend(src: [f32; 4], dst: [f32; 4]) -> [f32; 4] {
    let a = src[3];
    let mut out: [f32; 4] = std::array::from_fn(|c| src[c] * a + dst[c] * (1.0 - a));
    out[3] = a + dst[3] * (1.0 - a);
    out
}

/// One object's lights: those it evaluates (in both precisions) and the whole set.
struct Lights {
    f64: lit64::LightSet,
    f32: lit32::LightSet,
    list: crate::culling::LightList,
    all: std::sync::Arc<lit64::LightSet>,
}

impl Lights {
    /// The light of the whole set that entry `light` of this object's list is.
    fn original(&self, light: LightRef) -> LightRef {
        match light {
            LightRef::Point(k) => LightRef::Point(self.list.points[k] as usize),
            LightRef::Spot(k) => LightRef::Spot(self.list.spots[k] as usize),
            directional => directional,
        }
    }
}

/// Rasterises `scene` at its output size and MSAA setting.
pub fn rasterize(scene: &Scene, precision: Precision) -> Frame {
    rasterize_with_ids(scene, precision).0
}

/// Object index covering each pixel's first sample ([`NO_OBJECT`] over the background).
pub const NO_OBJECT: u32 = u32::MAX;

/// [`rasterize`], also returning per pixel the object that covers its first sample.
pub fn rasterize_with_ids(scene: &Scene, precision: Precision) -> (Frame, Vec<u32>) {
    let traced = rasterize_traced(scene, precision);
    (traced.frame, traced.objects)
}

/// A frame with what covers each pixel's first sample ([`NO_OBJECT`] over the background).
#[derive(Clone, Debug)]
pub struct Traced {
    /// The frame.
    pub frame: Frame,
    /// The object per pixel: occlusion edges and silhouettes lie where it changes.
    pub objects: Vec<u32>,
    /// The triangle per pixel (an index unique in the frame): facet edges lie where it changes.
    pub facets: Vec<u32>,
}

/// [`rasterize`], also returning what covers each pixel.
pub fn rasterize_traced(scene: &Scene, precision: Precision) -> Traced {
    let (w, h) = (scene.output.width, scene.output.height);
    // The CPU reference prunes lights per object exactly as the GPU does.
    let meshes: Vec<CpuMesh> = scene.objects.iter().map(object_mesh).collect();
    let set = std::sync::Arc::new(scene.light_set());
    let lights: Vec<Lights> = light_lists(scene, &meshes, true)
        .into_iter()
        .map(|list| {
            let f64 = list.select(&set);
            Lights { f32: f64.to_f32(), f64, list, all: set.clone() }
        })
        .collect();
    let shadows = ShadowMaps::render(scene, &meshes);
    let shader = Shader { scene, lights: &lights, shadows: &shadows, precision };
    let triangles = setup(&shader, &meshes);
    let spheres = RaySpheres::new(scene);
    let offsets: Vec<(i64, i64)> = sample_positions(scene.output.msaa)
        .iter()
        .map(|&(x, y)| ((x * SUBPIXEL) as i64, (y * SUBPIXEL) as i64))
        .collect();
    let bg = scene.output.background;
    let clear = [bg.x as f32, bg.y as f32, bg.z as f32, 0.0];
    let bands: Vec<Traced> = (0..h.div_ceil(BAND))
        .into_par_iter()
        .map(|band| {
            let (y0, y1) = (band * BAND, ((band + 1) * BAND).min(h));
            let ctx = Band { shader: &shader, offsets: &offsets, width: w, y0, y1, spheres: &spheres };
            ctx.render(&triangles, clear)
        })
        .collect();
    let mut traced = Traced { frame: Frame { width: w, height: h, pixels: vec![] }, objects: vec![], facets: vec![] };
    for band in bands {
        traced.frame.pixels.extend(band.frame.pixels);
        traced.objects.extend(band.objects);
        traced.facets.extend(band.facets);
    }
    traced
}

/// The rows `y0..y1` of the image, rendered independently of other bands.
struct Band<'a> {
    shader: &'a Shader<'a>,
    offsets: &'a [(i64, i64)],
    width: u32,
    y0: u32,
    y1: u32,
    spheres: &'a RaySpheres,
}

/// What ray-cast spheres' fragments need: the inverse view-projection (pixel → ray)
/// and, per object, its matrices and radius.
struct RaySpheres {
    inverse_view_proj: DMat4,
    view_proj: DMat4,
    objects: Vec<Option<(DMat4, DMat4, glam::DMat3, f64)>>,
}

impl RaySpheres {
    fn new(scene: &Scene) -> Self {
        let view_proj = scene.camera.view_projection(scene.output.width, scene.output.height);
        let objects = scene
            .objects
            .iter()
            .map(|o| match o.shape {
                crate::scene::Shape::Sphere { radius, .. } if o.shading == Shading::Raycast => {
                    let m = o.transform.matrix();
                    Some((m, m.inverse(), o.transform.normal_matrix(), radius))
                }
                _ => None,
            })
            .collect();
        Self { inverse_view_proj: view_proj.inverse(), view_proj, objects }
    }

    /// The unit ray, in object space of `inverse`, through pixel coordinates `(px, py)`.
    fn ray(&self, scene: &Scene, inverse: &DMat4, px: f64, py: f64) -> (DVec3, DVec3) {
        let (w, h) = (scene.output.width as f64, scene.output.height as f64);
        let far = self.inverse_view_proj * DVec4::new(2.0 * px / w - 1.0, 1.0 - 2.0 * py / h, 1.0, 1.0);
        let o = inverse.transform_point3(scene.camera.eye);
        (o, lit64::normalize_or(inverse.transform_point3(far.truncate() / far.w) - o, DVec3::NEG_Z))
    }

    /// The fragment of ray-cast sphere `object` at pixel `(x, y)`, as the GPU's: the
    /// samples whose rays hit (a bit mask), and colour and depth at the exact hit of the
    /// centre's ray, or of the first covered sample's where the centre misses; `None`
    /// where every ray misses.
    fn fragment(&self, band: &Band<'_>, object: usize, x: i64, y: i64) -> Option<([f32; 4], f64, u32)> {
        let (model, inverse, normal_matrix, r) = self.objects[object]?;
        let scene = band.shader.scene;
        let (px, py) = (x as f64, y as f64);
        let (o, mut d) = self.ray(scene, &inverse, px + 0.5, py + 0.5);
        let mut t = sphere_hit(o, d, r);
        let mut mask = 0u32;
        for (k, &(sx, sy)) in sample_positions(scene.output.msaa).iter().enumerate() {
            let (_, dk) = self.ray(scene, &inverse, px + sx, py + sy);
            if let Some(tk) = sphere_hit(o, dk, r) {
                mask |= 1 << k;
                if t.is_none() {
                    (d, t) = (dk, Some(tk));
                }
            }
        }
        let t = t.filter(|_| mask != 0)?;
        let p = o + t * d;
        let world = model.transform_point3(p);
        let clip = self.view_proj * world.extend(1.0);
        let material = &scene.materials[scene.objects[object].material].material;
        // The sphere's own normal is its exact tangent plane's.
        let normal = normal_matrix * p;
        let plane = lit64::normalize_or(normal, DVec3::Z);
        let c = band.shader.shade_at(object, material, (world, normal, plane), Some(true));
        Some(([c.x as f32, c.y as f32, c.z as f32, 1.0], clip.z / clip.w, mask))
    }
}

/// Distance along the unit ray `o + t d` to its first hit of `|p| = r` (the GPU's
/// stable form: closest point to the centre and half-chord); `None` for a miss or an
/// eye inside the sphere.
fn sphere_hit(o: DVec3, d: DVec3, r: f64) -> Option<f64> {
    let b = o.dot(d);
    let q = o - b * d;
    let h2 = r * r - q.dot(q);
    let t = -b - h2.max(0.0).sqrt();
    (h2 >= 0.0 && t >= 0.0).then_some(t)
}

impl Band<'_> {
    fn render(&self, triangles: &[ScreenTriangle], clear: [f32; 4]) -> Traced {
        let n = self.offsets.len();
        let pixels = (self.width * (self.y1 - self.y0)) as usize;
        let mut color = vec![clear; pixels * n];
        let mut depth = vec![1.0f64; pixels * n];
        let mut ids = vec![NO_OBJECT; pixels];
        let mut facets = vec![NO_OBJECT; pixels];
        let s = SUBPIXEL as i64;
        for (index, t) in triangles.iter().enumerate() {
            let (ya, yb) = (t.min.1.max(self.y0 as i64), t.max.1.min(self.y1 as i64 - 1));
            for y in ya..=yb {
                for x in t.min.0..=t.max.0 {
                    let base = ((y - self.y0 as i64) * self.width as i64 + x) as usize * n;
                    // Shaded once per pixel, on the first sample that passes (a ray-cast
                    // sphere's first, for its depth); None: discarded.
                    let mut shaded: Option<Option<([f32; 4], f64)>> = None;
                    let mut ray_cast: Option<Option<([f32; 4], f64, u32)>> = None;
                    for (k, &(ox, oy)) in self.offsets.iter().enumerate() {
                        let p = (x * s + ox, y * s + oy);
                        if !covers(t, p) {
                            continue;
                        }
                        let z = if t.raycast {
                            let fragment = *ray_cast.get_or_insert_with(|| self.spheres.fragment(self, t.object, x, y));
                            match fragment {
                                Some((c, z, mask)) if mask & (1 << k) != 0 => {
                                    shaded = Some(Some((c, z)));
                                    z
                                }
                                Some(_) => continue,
                                None => break,
                            }
                        } else {
                            let b = barycentrics(t, p);
                            t.depth[0] * b[0] + t.depth[1] * b[1] + t.depth[2] * b[2]
                        };
                        if !(z < depth[base + k]) {
                            continue;
                        }
                        let centre = (x * s + s / 2, y * s + s / 2);
                        let fragment = *shaded.get_or_insert_with(|| {
                            let b = barycentrics(t, centre);
                            shade_fragment(self.shader, t, (x, y), b).map(|c| (c, z))
                        });
                        let Some((c, _)) = fragment else { break };
                        if t.blend {
                            color[base + k] = blend(c, color[base + k]);
                            continue;
                        }
                        depth[base + k] = z;
                        color[base + k] = c;
                        if k == 0 {
                            ids[base / n] = t.object as u32;
                            facets[base / n] = index as u32;
                        }
                    }
                }
            }
        }
        let height = self.y1 - self.y0;
        let frame = Frame { width: self.width, height, pixels: color.chunks_exact(n).map(resolve).collect() };
        Traced { frame, objects: ids, facets }
    }
}

/// A shadow caster for [`depth_raster`]: its model matrix, mesh and, for alpha-masked
/// ones, the material whose alpha decides coverage.
pub(super) struct DepthCaster<'a> {
    pub model: DMat4,
    pub mesh: CpuMesh,
    pub masked: Option<&'a NamedMaterial>,
}

/// Depth-only rasterisation of `casters` into a `side²` map seen through `view_proj`, as
/// the GPU's shadow pass: both faces, one sample at each texel centre, masked casters'
/// fragments kept where their alpha reaches the cutoff, `Less` against a clear of 1,
/// depths stored as `f32` (row-major, row 0 at the top).
pub(super) fn depth_raster(view_proj: DMat4, side: u32, casters: &[DepthCaster<'_>]) -> Vec<f32> {
    let mode = DrawMode { gouraud: false, blend: false, cull_back: false, raycast: false };
    let mut triangles = Vec::new();
    for (index, c) in casters.iter().enumerate() {
        let vertices: Vec<ClipVertex> = (0..c.mesh.positions.len())
            .map(|i| {
                let world = c.model.transform_point3(c.mesh.positions[i].as_dvec3());
                let (uv, tint) = (c.mesh.uv(i).as_dvec2(), c.mesh.color(i).as_dvec4());
                let zero = DVec3::ZERO;
                ClipVertex { clip: view_proj * world.extend(1.0), world, normal: zero, color: zero, uv, tint }
            })
            .collect();
        for tri in c.mesh.indices.chunks_exact(3) {
            let poly = clip_polygon([0, 1, 2].map(|k| vertices[tri[k] as usize]));
            for k in 1..poly.len().saturating_sub(1) {
                triangles.extend(screen_triangle([poly[0], poly[k], poly[k + 1]], side, side, index, mode));
            }
        }
    }
    let s = SUBPIXEL as i64;
    (0..side.div_ceil(BAND))
        .into_par_iter()
        .flat_map_iter(|band| {
            let (y0, y1) = ((band * BAND) as i64, (((band + 1) * BAND).min(side)) as i64);
            let mut depth = vec![1.0f32; (side as i64 * (y1 - y0)) as usize];
            for t in &triangles {
                let masked = casters[t.object].masked;
                for y in t.min.1.max(y0)..=t.max.1.min(y1 - 1) {
                    for x in t.min.0..=t.max.0 {
                        let p = (x * s + s / 2, y * s + s / 2);
                        if !covers(t, p) {
                            continue;
                        }
                        let b = barycentrics(t, p);
                        let z = (t.depth[0] * b[0] + t.depth[1] * b[1] + t.depth[2] * b[2]) as f32;
                        let at = ((y - y0) * side as i64 + x) as usize;
                        if z < depth[at] && masked.is_none_or(|m| caster_covers(m, t, (x, y), b)) {
                            depth[at] = z;
                        }
                    }
                }
            }
            depth
        })
        .collect()
}

/// Box resolve: the mean of a pixel's samples.
fn resolve(samples: &[[f32; 4]]) -> [f32; 4] {
    let mut sum = [0.0f32; 4];
    for s in samples {
        for c in 0..4 {
            sum[c] += s[c];
        }
    }
    sum.map(|v| v / samples.len() as f32)
}
