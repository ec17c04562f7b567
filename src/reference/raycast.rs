//! Analytic ray-caster: exact ray–shape intersections in `f64`, normals from the
//! implicit function's gradient `∇f`, shading through [`crate::lighting::f64`].

use crate::lighting::LightRef;
use crate::lighting::f64 as lit;
use crate::output::Frame;
use crate::plan::sample_positions;
use crate::scene::{Object, Scene, Shape};
use glam::{DMat3, DMat4, DVec3};
use rayon::prelude::*;

/// The nearest surface point along a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Ray parameter (world units along the unit ray direction).
    pub t: f64,
    /// World-space point.
    pub point: DVec3,
    /// Unit world-space geometric normal (outward; not yet flipped towards the viewer).
    pub normal: DVec3,
    /// Index of the object hit.
    pub object: usize,
}

/// An object prepared for intersection: inverse transform and normal matrix.
#[derive(Clone)]
struct Prepared<'a> {
    object: &'a Object,
    to_object: DMat4,
    normal_matrix: DMat3,
}

fn prepare(scene: &Scene) -> Vec<Prepared<'_>> {
    scene
        .objects
        .iter()
        .map(|o| Prepared {
            object: o,
            to_object: o.transform.matrix().inverse(),
            normal_matrix: o.transform.normal_matrix(),
        })
        .collect()
}

/// The nearest hit of the ray `origin + t·dir` (unit `dir`) with `t` in `[t_min, t_max]`.
pub fn intersect_scene(scene: &Scene, origin: DVec3, dir: DVec3, t_min: f64, t_max: f64) -> Option<Hit> {
    nearest(&prepare(scene), origin, dir, t_min, t_max)
}

fn nearest(objects: &[Prepared], origin: DVec3, dir: DVec3, t_min: f64, t_max: f64) -> Option<Hit> {
    let mut best: Option<Hit> = None;
    for (index, p) in objects.iter().enumerate() {
        // The object-space ray keeps the world parameter t (the direction is not renormalised).
        let o = p.to_object.transform_point3(origin);
        let d = p.to_object.transform_vector3(dir);
        let limit = best.map_or(t_max, |b| b.t);
        if let Some((t, n_obj)) = intersect_shape(&p.object.shape, o, d, t_min, limit) {
            let normal = lit::normalize_or(p.normal_matrix * n_obj, DVec3::Y);
            best = Some(Hit { t, point: origin + dir * t, normal, object: index });
        }
    }
    best
}

/// Object-space intersection: nearest `t` in `[t_min, t_max]` and the (unnormalised) gradient there.
fn intersect_shape(shape: &Shape, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<(f64, DVec3)> {
    let in_range = |t: f64| t >= t_min && t <= t_max;
    match *shape {
        Shape::Sphere { radius, .. } => {
            // |o + t d|² = r²; normal ∇(p·p − r²) = 2p.
            let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - radius * radius);
            let disc = b * b - a * c;
            if disc < 0.0 {
                return None;
            }
            let root = disc.sqrt();
            // Numerically stable pair of roots (no cancellation between b and root).
            let q = -(b + root.copysign(b));
            let (t0, t1) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
            let t = [t0.min(t1), t0.max(t1)].into_iter().find(|&t| in_range(t))?;
            Some((t, crate::geometry::normals::sphere_gradient(o + d * t)))
        }
        Shape::Plane { size } => {
            // y = 0 with |x|, |z| ≤ size/2; normal ∇y = +Y.
            if d.y == 0.0 {
                return None;
            }
            let t = -o.y / d.y;
            let p = o + d * t;
            let h = size / 2.0;
            (in_range(t) && p.x.abs() <= h && p.z.abs() <= h).then_some((t, DVec3::Y))
        }
        Shape::Cube { size } => intersect_box(o, d, size / 2.0, t_min, t_max),
        Shape::Torus { major, minor, .. } => intersect_torus(o, d, major, minor, t_min, t_max),
        Shape::Mesh { ref mesh, .. } => intersect_mesh(mesh, o, d, t_min, t_max),
    }
}

/// Nearest triangle hit (Möller–Trumbore in f64, every triangle: the mesh is its own
/// ground truth), with the vertex normals interpolated at the hit.
fn intersect_mesh(mesh: &crate::geometry::CpuMesh, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<(f64, DVec3)> {
    let mut best: Option<(f64, DVec3)> = None;
    for tri in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [0, 1, 2].map(|k| mesh.positions[tri[k] as usize].as_dvec3());
        let (e1, e2) = (b - a, c - a);
        let p = d.cross(e2);
        let det = e1.dot(p);
        if det.abs() < 1e-300 {
            continue;
        }
        let s = o - a;
        let u = s.dot(p) / det;
        let q = s.cross(e1);
        let v = d.dot(q) / det;
        let t = e2.dot(q) / det;
        if u < 0.0 || v < 0.0 || u + v > 1.0 || t < t_min || t > best.map_or(t_max, |b| b.0) {
            continue;
        }
        let [na, nb, nc] = [0, 1, 2].map(|k| mesh.normals[tri[k] as usize].as_dvec3());
        best = Some((t, na * (1.0 - u - v) + nb * u + nc * v));
    }
    best
}

/// Slab test for the box `|p|∞ ≤ h`; the normal is the axis of the face hit.
fn intersect_box(o: DVec3, d: DVec3, h: f64, t_min: f64, t_max: f64) -> Option<(f64, DVec3)> {
    let inv = d.recip();
    let t0 = (DVec3::splat(-h) - o) * inv;
    let t1 = (DVec3::splat(h) - o) * inv;
    let (near, far) = (t0.min(t1), t0.max(t1));
    let t_enter = near.max_element();
    let t_exit = far.min_element();
    if t_enter > t_exit {
        return None;
    }
    let t = if t_enter >= t_min { t_enter } else { t_exit };
    if t < t_min || t > t_max {
        return None;
    }
    let p = o + d * t;
    let a = p.abs();
    let n = if a.x >= a.y && a.x >= a.z {
        DVec3::X * p.x.signum()
    } else if a.y >= a.z {
        DVec3::Y * p.y.signum()
    } else {
        DVec3::Z * p.z.signum()
    };
    Some((t, n))
}

/// Torus `f(p) = (|p|² + R² − r²)² − 4R²(x² + z²) = 0` around +Y; the quartic in t is
/// bracketed by sampling inside the bounding sphere, then refined by bisection to
/// full `f64` precision. `∇f = 4(|p|² + R² − r²) p − 8R² (x, 0, z)`.
fn intersect_torus(o: DVec3, d: DVec3, major: f64, minor: f64, t_min: f64, t_max: f64) -> Option<(f64, DVec3)> {
    let f = |t: f64| {
        let p = o + d * t;
        let k = p.dot(p) + major * major - minor * minor;
        k * k - 4.0 * major * major * (p.x * p.x + p.z * p.z)
    };
    // Bounding sphere of radius R + r limits the search interval.
    let bound = major + minor;
    let (a, b, c) = (d.dot(d), o.dot(d), o.dot(o) - bound * bound);
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    let lo = ((-b - root) / a).max(t_min);
    let hi = ((-b + root) / a).min(t_max);
    if lo > hi {
        return None;
    }
    // Steps much finer than the tube so no pair of crossings hides inside one step.
    let steps = (((hi - lo) * a.sqrt() / minor) * 16.0).ceil().clamp(64.0, 65536.0) as usize;
    let dt = (hi - lo) / steps as f64;
    let mut t_prev = lo;
    let mut f_prev = f(lo);
    for i in 1..=steps {
        let t = lo + dt * i as f64;
        let f_t = f(t);
        if f_prev.signum() != f_t.signum() || f_t == 0.0 {
            let t_hit = bisect(&f, t_prev, t, f_prev);
            let p = o + d * t_hit;
            return Some((t_hit, crate::geometry::normals::torus_gradient(p, major, minor)));
        }
        (t_prev, f_prev) = (t, f_t);
    }
    None
}

fn bisect(f: &impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, f_lo: f64) -> f64 {
    let sign_lo = f_lo.signum();
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid).signum() == sign_lo {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// What a camera ray is traced against: every object, and the ones that cast shadows.
struct World<'a> {
    objects: Vec<Prepared<'a>>,
    casters: Vec<Prepared<'a>>,
    lights: lit::LightSet,
}

/// Exact visibility of `light` from `x` (outward normal `normal`, incident `incident`):
/// 0 where a shadow ray towards the light hits a casting object first, else 1; 1 for
/// lights without shadows and where the light's contribution is 0 anyway. A shadowed
/// sphere light's is the unblocked fraction of [`CAP_RAYS`]² rays over its cap, a rect's and a
/// disc's of as many to the centres of its cells.
fn shadow_ray(world: &World, light: LightRef, x: DVec3, (n, normal): (DVec3, DVec3), incident: &lit::Incident) -> f64 {
    let set = &world.lights;
    match light {
        LightRef::Sphere(i) if i < set.shadowed_spheres => return cap_visibility(world, &set.spheres[i], x, normal),
        LightRef::Rect(i) if i < set.shadowed_rects => return rect_visibility(world, &set.rects[i], x, normal),
        LightRef::Disc(i) if i < set.shadowed_discs => return disc_visibility(world, &set.discs[i], x, normal),
        LightRef::Sphere(_) | LightRef::Rect(_) | LightRef::Disc(_) => return 1.0,
        _ => {}
    }
    let reach = match light {
        LightRef::Point(i) if i < set.shadowed_points => set.points[i].position.distance(x),
        LightRef::Spot(i) if i < set.shadowed_spots => set.spots[i].position.distance(x),
        LightRef::Directional(i) if i < set.shadowed_directionals => f64::INFINITY,
        _ => return 1.0,
    };
    if !lit::needs_visibility(incident, n) {
        return 1.0;
    }
    // Leave the surface on the light's side, a hair away (scaled to where we are).
    let eps = 1e-9 * (1.0 + x.abs().max_element());
    let origin = x + lit::facing_light(normal, incident.l) * eps;
    let blocked = nearest(&world.casters, origin, incident.l, eps, reach - 2.0 * eps).is_some();
    if blocked { 0.0 } else { 1.0 }
}

/// Rings and sectors of the rays a shadowed sphere light's visibility casts over its cap.
pub const CAP_RAYS: u32 = 8;

/// The fraction of the cap a sphere light subtends from `x` (surface normal `normal`)
/// that no caster hides: rays through the centres of `CAP_RAYS` rings of equal solid angle
/// by `CAP_RAYS` sectors, each up to the sphere; 1 inside it.
fn cap_visibility(world: &World, light: &lit::SphereLight, x: DVec3, normal: DVec3) -> f64 {
    let to = light.centre - x;
    let d = to.length();
    // Guards a point inside (or on) the sphere: nothing lies between it and the light.
    if !(d > light.radius) {
        return 1.0;
    }
    let axis = to / d;
    let cos_sigma = (1.0 - (light.radius / d).powi(2)).sqrt();
    let (t, b) = axis.any_orthonormal_pair();
    let eps = 1e-9 * (1.0 + x.abs().max_element());
    let origin = x + lit::facing_light(normal, axis) * eps;
    let k = f64::from(CAP_RAYS);
    let mut open = 0u32;
    for ring in 0..CAP_RAYS {
        let c = 1.0 - (1.0 - cos_sigma) * (f64::from(ring) + 0.5) / k;
        let s = (1.0 - c * c).max(0.0).sqrt();
        for sector in 0..CAP_RAYS {
            let phi = std::f64::consts::TAU * (f64::from(sector) + 0.5) / k;
            let dir = axis * c + (t * phi.cos() + b * phi.sin()) * s;
            // Up to where the ray meets the sphere: d c − √(r² − d² s²).
            let reach = d * c - (light.radius * light.radius - d * d * s * s).max(0.0).sqrt();
            open += u32::from(nearest(&world.casters, origin, dir, eps, reach - 2.0 * eps).is_none());
        }
    }
    f64::from(open) / (k * k)
}

/// The fraction of `CAP_RAYS`² rays from `x` (normal `normal`) to the centres of a rect light's
/// cells that no caster stops.
fn rect_visibility(world: &World, light: &lit::RectLight, x: DVec3, normal: DVec3) -> f64 {
    let k = f64::from(CAP_RAYS);
    let eps = 1e-9 * (1.0 + x.abs().max_element());
    let origin = x + lit::facing_light(normal, light.centre - x) * eps;
    let mut open = 0u32;
    for i in 0..CAP_RAYS {
        for j in 0..CAP_RAYS {
            let (s, t) = ((f64::from(i) + 0.5) / k * 2.0 - 1.0, (f64::from(j) + 0.5) / k * 2.0 - 1.0);
            let to = light.centre + light.half_width * s + light.half_height * t - x;
            let d = to.length();
            open += u32::from(nearest(&world.casters, origin, to / d, eps, d - 2.0 * eps).is_none());
        }
    }
    f64::from(open) / (k * k)
}

/// The fraction of `CAP_RAYS`² rays from `x` (normal `normal`) to the centres of a disc light's
/// cells (`CAP_RAYS` rings of equal area by as many sectors) that no caster stops.
fn disc_visibility(world: &World, light: &lit::DiscLight, x: DVec3, normal: DVec3) -> f64 {
    let k = f64::from(CAP_RAYS);
    let eps = 1e-9 * (1.0 + x.abs().max_element());
    let origin = x + lit::facing_light(normal, light.centre - x) * eps;
    let (u, v) = light.normal.any_orthonormal_pair();
    let mut open = 0u32;
    for ring in 0..CAP_RAYS {
        let s = light.radius * ((f64::from(ring) + 0.5) / k).sqrt();
        for sector in 0..CAP_RAYS {
            let phi = std::f64::consts::TAU * (f64::from(sector) + 0.5) / k;
            let to = light.centre + (u * phi.cos() + v * phi.sin()) * s - x;
            let d = to.length();
            open += u32::from(nearest(&world.casters, origin, to / d, eps, d - 2.0 * eps).is_none());
        }
    }
    f64::from(open) / (k * k)
}

/// Radiance along one camera ray, or `None` where it misses everything.
fn trace(scene: &Scene, world: &World, origin: DVec3, dir: DVec3) -> Option<DVec3> {
    let objects = &world.objects;
    let forward = (scene.camera.target - scene.camera.eye).normalize();
    let cos = dir.dot(forward);
    // The GPU clips at the near and far planes (view depth = t · cos).
    let hit = nearest(objects, origin, dir, scene.camera.near / cos, scene.camera.far / cos)?;
    let v = -dir;
    // Two-sided: the normal faces the viewer.
    let n = if hit.normal.dot(v) < 0.0 { -hit.normal } else { hit.normal };
    let material = &scene.materials[scene.objects[hit.object].material].material;
    let visibility = |light, incident: &lit::Incident| shadow_ray(world, light, hit.point, (n, hit.normal), incident);
    Some(lit::shade_visible(material, &world.lights, hit.point, n, v, scene.blinn(), visibility))
}

/// Ray-casts `scene` at its output size: one ray through each pixel centre
/// (MSAA 1) or the mean of the four standard sample positions (MSAA 4); alpha is
/// the fraction of samples that hit. Surfaces are shaded with their materials'
/// factors: textures, vertex colours and alpha are not ray-cast (the ground truth
/// is for the lighting and geometry). Lights with shadows on are tested with an exact
/// shadow ray per shading point (hard shadows: a point light has no extent).
pub fn raycast(scene: &Scene) -> Frame {
    raycast_counting(scene, &std::sync::atomic::AtomicUsize::new(0))
}

/// Validates `scene` and ray-casts it as written (`shade render --backend raycast`).
pub fn render(scene: &Scene) -> crate::error::Result<Frame> {
    scene.validate()?;
    Ok(raycast(scene))
}

/// The object seen through each pixel's centre (`u32::MAX` where none), row-major: what the
/// error budget's occlusion edges are found from.
pub fn object_ids(scene: &Scene) -> Vec<u32> {
    let (w, h) = (scene.output.width, scene.output.height);
    let objects = prepare(scene);
    let forward = (scene.camera.target - scene.camera.eye).normalize();
    let id = |i: u32| {
        let (o, d) = scene.camera.ray(w, h, (i % w) as f64 + 0.5, (i / w) as f64 + 0.5);
        let cos = d.dot(forward);
        let hit = nearest(&objects, o, d, scene.camera.near / cos, scene.camera.far / cos);
        hit.map_or(u32::MAX, |hit| hit.object as u32)
    };
    (0..w * h).into_par_iter().map(id).collect()
}

/// What is seen through the centre of every `step`-th pixel in each direction (none where the
/// ray meets nothing): a sample of the frame's shaded points.
pub fn sample_hits(scene: &Scene, step: u32) -> Vec<Hit> {
    let (w, h) = (scene.output.width, scene.output.height);
    let objects = prepare(scene);
    let forward = (scene.camera.target - scene.camera.eye).normalize();
    let step = step.max(1);
    let pixels: Vec<(u32, u32)> =
        (0..h).step_by(step as usize).flat_map(|y| (0..w).step_by(step as usize).map(move |x| (x, y))).collect();
    let hit = |&(x, y): &(u32, u32)| {
        let (o, d) = scene.camera.ray(w, h, x as f64 + 0.5, y as f64 + 0.5);
        let cos = d.dot(forward);
        nearest(&objects, o, d, scene.camera.near / cos, scene.camera.far / cos)
    };
    pixels.par_iter().filter_map(hit).collect()
}

/// [`raycast`], adding one to `rows_done` as each row of pixels is finished (progress for
/// a caller on another thread, such as the viewer's error view).
pub fn raycast_counting(scene: &Scene, rows_done: &std::sync::atomic::AtomicUsize) -> Frame {
    let (w, h) = (scene.output.width, scene.output.height);
    let objects = prepare(scene);
    let casters = objects.iter().filter(|o| !scene.materials[o.object.material].blends()).cloned().collect();
    let world = World { objects, casters, lights: scene.light_set() };
    let background = scene.output.background;
    let samples = sample_positions(scene.output.msaa);
    let pixel = |x: f64, y: f64| {
        let (mut sum, mut hits) = (DVec3::ZERO, 0);
        for &(sx, sy) in samples {
            let (o, d) = scene.camera.ray(w, h, x + sx, y + sy);
            let hit = trace(scene, &world, o, d);
            hits += hit.is_some() as u32;
            sum += hit.unwrap_or(background);
        }
        let n = samples.len() as f64;
        let c = sum / n;
        [c.x as f32, c.y as f32, c.z as f32, (hits as f64 / n) as f32]
    };
    let rows: Vec<Vec<[f32; 4]>> = (0..h)
        .into_par_iter()
        .map(|y| {
            let row = (0..w).map(|x| pixel(x as f64, y as f64)).collect();
            rows_done.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            row
        })
        .collect();
    Frame { width: w, height: h, pixels: rows.concat() }
}
