//! CPU rasteriser mirroring the GPU pipeline: the same vertex transform, near/far
//! clipping, vertices snapped to the 1/256-pixel grid, exact integer edge tests
//! with the top-left fill rule at pixel centres (or the standard 4× MSAA
//! positions), perspective-correct interpolation, a `Less` depth test, shading once
//! per pixel at its centre, and a box resolve. Shading goes through
//! [`crate::lighting`] in `f64` (default) or `f32`. Textures are read through
//! [`crate::texture::Texture::sample`] with the level of detail from the pixel quad's
//! differences (coarse derivatives, as the GPU's), masked fragments are discarded,
//! single-sided materials cull back faces, and blended objects are composited in the
//! GPU's draw order (the plan's, [`crate::plan::draw_order`]) with `c = α c_src + (1 − α) c_dst`.

use super::shadow::ShadowMaps;
use super::triangles::{
    BAND, ClipVertex, DrawMode, Footprint, SUBPIXEL, ScreenTriangle, barycentrics, clip_polygon, covers,
    perspective_weights, screen_triangle, surface_alpha,
};
use crate::error::Result;
use crate::lighting::LightRef;
use crate::lighting::{f32 as lit32, f64 as lit64};
use crate::output::Frame;
use crate::plan::{Capabilities, ClusterGrid, DrawnMesh, FramePlan, LightList, sample_positions};
use crate::prepare::{Prepared, Request};
use crate::scene::{NamedMaterial, Scene, Shading};
use glam::{DMat4, DVec3, DVec4};
use rayon::prelude::*;

/// Arithmetic the shading is evaluated in.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Precision {
    /// `f64` throughout: the reference.
    #[default]
    F64,
    /// `f32` lighting, as the GPU computes it.
    F32,
}

/// What shading a fragment or vertex needs: the scene, each object's lights, the shadow
/// maps and the arithmetic.
struct Shader<'a> {
    scene: &'a Scene,
    lights: &'a [Lights],
    /// In clustered plans: the grid and each cluster's lights (made on first use), and
    /// every light (what Gouraud vertices evaluate where lights are too many for lists).
    clusters: Option<Clustered<'a>>,
    shadows: &'a ShadowMaps,
    precision: Precision,
}

/// A clustered plan's lights, as the GPU reads them.
struct Clustered<'a> {
    grid: &'a ClusterGrid,
    cells: Vec<std::sync::OnceLock<Lights>>,
    every: Lights,
    /// What a point in a cluster without geometry evaluates (none: no fragment is there).
    none: Lights,
    storage: bool,
}

impl Shader<'_> {
    /// The lights shading at `world` evaluates: its cluster's per pixel in clustered plans;
    /// per vertex (`per_vertex`) the object's list, or every light where the plan's lights
    /// are past the lists' capacity; otherwise the object's list (as the generated shader).
    fn lights_at(&self, object: usize, world: DVec3, per_vertex: bool) -> &Lights {
        match &self.clusters {
            Some(c) if !per_vertex => match c.grid.cluster_of(world) {
                Some(k) => c.cells[k].get_or_init(|| {
                    let (points, spots) = c.grid.lights_of(k);
                    Lights::of(LightList::new(&c.every.all, points.to_vec(), spots.to_vec()), &c.every.all)
                }),
                None => &c.none,
            },
            Some(c) if c.storage => &c.every,
            _ => &self.lights[object],
        }
    }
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
        let lights = self.lights_at(object, world, front.is_none());
        let visibility = |n: DVec3, light: LightRef, l: DVec3, radiance: DVec3| {
            let incident = lit64::Incident { l, radiance };
            self.shadows.visibility(&lights.all, lights.original(light), world, (n, plane), &incident)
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

/// Every object's triangles, transformed, clipped and set up for rasterisation, in the plan's
/// draw order; with `sliver` (in fixed-point units), also the culled back faces no higher than
/// that, drawn as front faces: slivers seen edge on, whose winding a vertex moved by that much
/// relative to the opposite edge turns.
fn setup(shader: &Shader<'_>, plan: &FramePlan, meshes: &[DrawnMesh], sliver: Option<f64>) -> Vec<ScreenTriangle> {
    let scene = shader.scene;
    let (w, h) = (scene.output.width, scene.output.height);
    let view_proj = scene.camera.view_projection(w, h);
    let mut out = Vec::new();
    for &index in &plan.order {
        let (object, mesh) = (&scene.objects[index], &*meshes[index].mesh);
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
                let Some(most) = sliver.filter(|_| mode.cull_back && !mode.raycast) else { continue };
                let flipped = screen_triangle([poly[0], poly[k + 1], poly[k]], w, h, index, mode);
                out.extend(flipped.filter(|t| {
                    let [a, b, c] = t.fixed.map(|(x, y)| glam::DVec2::new(x as f64, y as f64));
                    let longest = a.distance(b).max(b.distance(c)).max(c.distance(a));
                    t.area as f64 <= most * longest
                }));
            }
        }
    }
    out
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
    list: LightList,
    all: std::sync::Arc<lit64::LightSet>,
}

impl Lights {
    /// The lights of `list`, from the whole set `all`.
    fn of(list: LightList, all: &std::sync::Arc<lit64::LightSet>) -> Self {
        let f64 = list.select(all);
        Lights { f32: f64.to_f32(), f64, list, all: all.clone() }
    }

    /// The light of the whole set that entry `light` of this object's list is.
    fn original(&self, light: LightRef) -> LightRef {
        match light {
            LightRef::Point(k) => LightRef::Point(self.list.points[k] as usize),
            LightRef::Spot(k) => LightRef::Spot(self.list.spots[k] as usize),
            unlisted => unlisted,
        }
    }
}

/// Prepares `scene` for the CPU ([`Prepared::new`] with [`Capabilities::CPU`]) and
/// rasterises it at its output size and MSAA setting.
pub fn rasterize(scene: &Scene, precision: Precision) -> Result<Frame> {
    Ok(rasterize_traced(scene, precision)?.frame)
}

/// Object index covering each pixel's first sample ([`NO_OBJECT`] over the background).
pub const NO_OBJECT: u32 = u32::MAX;

/// [`rasterize`], also returning per pixel the object that covers its first sample.
pub fn rasterize_with_ids(scene: &Scene, precision: Precision) -> Result<(Frame, Vec<u32>)> {
    let traced = rasterize_traced(scene, precision)?;
    Ok((traced.frame, traced.objects))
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
    /// Per pixel, whether a fragment that wrote a sample was shaded at a centre farther
    /// outside its triangle than the triangle is high across the nearest edge (a barycentric
    /// below −1; MSAA: the attributes extrapolated, as the GPU's are, with weights beyond the
    /// interpolation's own range, so a rounding error grows with them: slivers).
    pub extrapolated: Vec<bool>,
}

/// [`rasterize`], also returning what covers each pixel.
pub fn rasterize_traced(scene: &Scene, precision: Precision) -> Result<Traced> {
    let frame = Prepared::new(scene, &Request::default(), &Capabilities::CPU)?;
    Ok(draw(&frame, precision))
}

/// Rasterises a prepared frame, with what covers each pixel: the CPU twin of
/// [`crate::gpu::Renderer::draw`], drawing the same plan, meshes and shadow views.
pub fn draw(frame: &Prepared, precision: Precision) -> Traced {
    let mut frames = draw_moved(frame, precision, &[glam::DVec2::ZERO], 0.0);
    frames.swap_remove(0)
}

/// [`draw`] once per entry of `moves`, every vertex moved by it (in pixels, rounded to the
/// 1/256-pixel grid the vertices snap to) after snapping: what a driver that snaps onto
/// another point of a coarser grid draws (the Vulkan specification allows 1/16 pixel). The
/// moved frames (not one moved by zero) also draw, as front faces, the culled back faces whose
/// smallest height is at most `sliver` pixels: where vertices may move that much apart, such
/// a sliver's winding may turn. The shadow maps and light lists are made once; ray-cast
/// spheres' surfaces do not move (their rays go through the pixels), their proxies' coverage does.
pub fn draw_moved(frame: &Prepared, precision: Precision, moves: &[glam::DVec2], sliver: f64) -> Vec<Traced> {
    let (scene, plan) = (frame.scene(), frame.plan());
    let (w, h) = (scene.output.width, scene.output.height);
    let set = std::sync::Arc::new(plan.lights.clone());
    let lights: Vec<Lights> = plan.objects.iter().map(|o| Lights::of(o.lights.clone(), &set)).collect();
    // Lists the GPU builds are built here on the CPU: the same, but for lights adding zeros.
    let grid = plan.clusters.as_ref().map(|g| g.cpu_lists((&plan.lights, &plan.reach)));
    let clusters = grid.as_deref().map(|grid| Clustered {
        grid,
        cells: (0..grid.cells.len()).map(|_| std::sync::OnceLock::new()).collect(),
        every: Lights::of(LightList::all(&set), &set),
        none: Lights::of(LightList::default(), &set),
        storage: plan.features.storage_lights,
    });
    let shadows = ShadowMaps::render(frame);
    let shader = Shader { scene, lights: &lights, clusters, shadows: &shadows, precision };
    let snapped = setup(&shader, plan, frame.meshes(), None);
    let slivers = moves.iter().any(|m| *m != glam::DVec2::ZERO) && sliver > 0.0;
    let with_slivers = slivers.then(|| setup(&shader, plan, frame.meshes(), Some(sliver * SUBPIXEL)));
    let spheres = RaySpheres::new(scene);
    let offsets: Vec<(i64, i64)> = sample_positions(scene.output.msaa)
        .iter()
        .map(|&(x, y)| ((x * SUBPIXEL) as i64, (y * SUBPIXEL) as i64))
        .collect();
    let bg = scene.output.background;
    let clear = [bg.x as f32, bg.y as f32, bg.z as f32, 0.0];
    let draw = |triangles: &[ScreenTriangle], by: glam::DVec2| {
        let bands: Vec<Traced> = (0..h.div_ceil(BAND))
            .into_par_iter()
            .map(|band| {
                let (y0, y1) = (band * BAND, ((band + 1) * BAND).min(h));
                let ctx = Band { shader: &shader, offsets: &offsets, width: w, y0, y1, spheres: &spheres, by };
                ctx.render(triangles, clear)
            })
            .collect();
        let mut traced = Traced {
            frame: Frame { width: w, height: h, pixels: vec![] },
            objects: vec![],
            facets: vec![],
            extrapolated: vec![],
        };
        for band in bands {
            traced.frame.pixels.extend(band.frame.pixels);
            traced.objects.extend(band.objects);
            traced.facets.extend(band.facets);
            traced.extrapolated.extend(band.extrapolated);
        }
        traced
    };
    moves
        .iter()
        .map(|by| {
            let fixed = ((by.x * SUBPIXEL).round() as i64, (by.y * SUBPIXEL).round() as i64);
            if fixed == (0, 0) {
                return draw(&snapped, glam::DVec2::ZERO);
            }
            let all = with_slivers.as_ref().unwrap_or(&snapped);
            let moved: Vec<ScreenTriangle> = all.iter().map(|t| t.moved(fixed, w, h)).collect();
            draw(&moved, glam::DVec2::new(fixed.0 as f64, fixed.1 as f64) / SUBPIXEL)
        })
        .collect()
}

/// The rows `y0..y1` of the image, rendered independently of other bands.
struct Band<'a> {
    shader: &'a Shader<'a>,
    offsets: &'a [(i64, i64)],
    width: u32,
    y0: u32,
    y1: u32,
    spheres: &'a RaySpheres,
    /// How far the geometry is moved (pixels): ray-cast spheres' rays move the other way.
    by: glam::DVec2,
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
        let (px, py) = (x as f64 - band.by.x, y as f64 - band.by.y);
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
        let mut extrapolated = vec![false; pixels];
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
                            extrapolated[base / n] |= !t.raycast && b.iter().any(|&w| w < -1.0);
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
        Traced { frame, objects: ids, facets, extrapolated }
    }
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
