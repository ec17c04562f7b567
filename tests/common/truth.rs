//! An independent ray-caster: the truth the tests hold every backend to.
//!
//! It shares no code with what it checks. It never calls `shade::lighting`,
//! `shade::geometry`, `shade::reference`, `Camera`'s or `Transform`'s methods or
//! `Scene::light_set`: it reads the scene as plain data and derives everything
//! from the definitions in README's "The shading model" and "Scene format":
//! - camera: right-handed look-at, vertical field of view, pixel centres at
//!   `(i + ½, j + ½)`, row 0 at the top, clipped at the near and far planes;
//! - placement `M = T · Rz · Ry · Rx · S` (rotations in degrees, X first), written
//!   out entry by entry; normals through the inverse transpose, which for a
//!   rotation times a diagonal scale is `R · S⁻¹` (R orthogonal);
//! - shapes: sphere `|p| = r`, plane `y = 0` within `|x|, |z| ≤ size/2`, cube
//!   `|p|∞ ≤ size/2`, torus by sphere tracing its distance function
//!   `|(|p_xz| − R, p_y)| − r` (a different method and a different gradient from the
//!   library's quartic);
//! - lighting: `I = E + R_a L_a + Σ att L (R_d max(n·l, 0) + [n·l > 0] R_s lobe)`,
//!   written plainly with the normal turned to the viewer (two-sided), hard
//!   shadows by a shadow ray for lights that ask.
//!
//! It reads scenes through its own reader ([`scene`]: the TOML file parsed here, glTF
//! with the `gltf` crate), never through shade's `Scene`. Scenes it cannot judge
//! analytically (meshes, textures, non-opaque materials, ray-cast shading aside) are refused
//! with [`Truth::from_scene`] returning `None`; [`raster`] judges those, and every shading
//! path, triangle by triangle.
#![allow(dead_code)]

#[path = "truth_raster.rs"]
pub mod raster;
#[path = "truth_scene.rs"]
pub mod scene;

use glam::DVec3;
use scene::{Alpha, Light, Shape};

/// A 3×3 matrix as rows, with the few operations the truth needs.
#[derive(Clone, Copy, Debug)]
pub struct M3(pub [[f64; 3]; 3]);

impl M3 {
    /// `self · v`.
    pub fn mul_vec(&self, v: DVec3) -> DVec3 {
        let r = self.0;
        DVec3::new(
            r[0][0] * v.x + r[0][1] * v.y + r[0][2] * v.z,
            r[1][0] * v.x + r[1][1] * v.y + r[1][2] * v.z,
            r[2][0] * v.x + r[2][1] * v.y + r[2][2] * v.z,
        )
    }

    /// `self · other`.
    pub fn mul(&self, other: &M3) -> M3 {
        let (a, b) = (self.0, other.0);
        M3(std::array::from_fn(|i| std::array::from_fn(|j| (0..3).map(|k| a[i][k] * b[k][j]).sum())))
    }

    /// The transpose.
    pub fn transpose(&self) -> M3 {
        let a = self.0;
        M3(std::array::from_fn(|i| std::array::from_fn(|j| a[j][i])))
    }
}

/// Rotation by `deg` degrees about X (right-handed: Y turns towards Z).
pub fn rot_x(deg: f64) -> M3 {
    let (s, c) = deg.to_radians().sin_cos();
    M3([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
}

/// Rotation by `deg` degrees about Y (Z turns towards X).
pub fn rot_y(deg: f64) -> M3 {
    let (s, c) = deg.to_radians().sin_cos();
    M3([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
}

/// Rotation by `deg` degrees about Z (X turns towards Y).
pub fn rot_z(deg: f64) -> M3 {
    let (s, c) = deg.to_radians().sin_cos();
    M3([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
}

/// `R = Rz · Ry · Rx` for rotations given in degrees about X, Y, Z (X applied first).
pub fn rotation(deg: DVec3) -> M3 {
    rot_z(deg.z).mul(&rot_y(deg.y)).mul(&rot_x(deg.x))
}

/// An object placed in the world: `p_world = R · S · p + T`.
#[derive(Clone, Copy, Debug)]
pub struct Placement {
    /// Rotation `Rz · Ry · Rx`.
    pub r: M3,
    /// Scale per axis (the diagonal of S).
    pub s: DVec3,
    /// Translation.
    pub t: DVec3,
}

impl Placement {
    /// World point → object point: `S⁻¹ Rᵀ (p − T)`.
    pub fn to_object(&self, p: DVec3) -> DVec3 {
        self.r.transpose().mul_vec(p - self.t) / self.s
    }

    /// World direction → object direction (not renormalised: t is kept).
    pub fn dir_to_object(&self, d: DVec3) -> DVec3 {
        self.r.transpose().mul_vec(d) / self.s
    }

    /// Object point → world point.
    pub fn to_world(&self, p: DVec3) -> DVec3 {
        self.r.mul_vec(p * self.s) + self.t
    }

    /// Object-space normal → unit world normal: `(R S)⁻ᵀ n = R S⁻¹ n`.
    pub fn normal_to_world(&self, n: DVec3) -> DVec3 {
        self.r.mul_vec(n / self.s).normalize()
    }
}

/// A shape in its own space, as the scene format defines it.
#[derive(Clone, Copy, Debug)]
enum Solid {
    Sphere(f64),
    Plane(f64),
    Cube(f64),
    Torus(f64, f64),
}

/// The nearest positive root of `a t² + 2 b t + c = 0` above `t_min`.
fn quadratic(a: f64, b: f64, c: f64, t_min: f64) -> Option<f64> {
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    [(-b - root) / a, (-b + root) / a].into_iter().find(|&t| t > t_min)
}

impl Solid {
    /// Nearest hit `t > t_min` of the object-space ray `o + t d`, and the object-space normal.
    fn hit(&self, o: DVec3, d: DVec3, t_min: f64) -> Option<(f64, DVec3)> {
        match *self {
            Solid::Sphere(r) => {
                let t = quadratic(d.dot(d), o.dot(d), o.dot(o) - r * r, t_min)?;
                Some((t, o + d * t))
            }
            Solid::Plane(size) => {
                let t = -o.y / d.y;
                let p = o + d * t;
                (t > t_min && p.x.abs() <= size / 2.0 && p.z.abs() <= size / 2.0).then_some((t, DVec3::Y))
            }
            Solid::Cube(size) => {
                let h = size / 2.0;
                let mut enter = f64::NEG_INFINITY;
                let mut exit = f64::INFINITY;
                for k in 0..3 {
                    let (a, b) = ((-h - o[k]) / d[k], (h - o[k]) / d[k]);
                    enter = enter.max(a.min(b));
                    exit = exit.min(a.max(b));
                }
                let t = [enter, exit].into_iter().find(|&t| t > t_min && enter <= exit)?;
                let p = o + d * t;
                let k = (0..3).max_by(|&i, &j| p[i].abs().total_cmp(&p[j].abs()))?;
                let mut n = DVec3::ZERO;
                n[k] = p[k].signum();
                Some((t, n))
            }
            Solid::Torus(major, minor) => torus_hit(major, minor, o, d, t_min),
        }
    }
}

/// Signed distance to the torus around +Y: `|(|p_xz| − R, p_y)| − r`.
fn torus_distance(major: f64, minor: f64, p: DVec3) -> f64 {
    let q = (p.x * p.x + p.z * p.z).sqrt() - major;
    (q * q + p.y * p.y).sqrt() - minor
}

/// Sphere tracing along `o + t d` (object space, `d` not unit): steps of `distance / |d|`
/// never pass the surface; converged to 1e-12 of the tube radius. The normal is the
/// distance function's gradient: `(x q/ρ, y, z q/ρ)` with `ρ = |p_xz|`, `q = ρ − R`.
fn torus_hit(major: f64, minor: f64, o: DVec3, d: DVec3, t_min: f64) -> Option<(f64, DVec3)> {
    // March only inside the bounding sphere of radius R + r.
    let bound = major + minor;
    let disc = o.dot(d).powi(2) - d.dot(d) * (o.dot(o) - bound * bound);
    if disc < 0.0 {
        return None;
    }
    let exit = (-o.dot(d) + disc.sqrt()) / d.dot(d);
    let speed = d.length();
    let mut t = t_min.max((-o.dot(d) - disc.sqrt()) / d.dot(d));
    for _ in 0..100_000 {
        if t > exit {
            return None;
        }
        let p = o + d * t;
        let dist = torus_distance(major, minor, p);
        if dist < 1e-12 * minor {
            let rho = (p.x * p.x + p.z * p.z).sqrt();
            let q = rho - major;
            return Some((t, DVec3::new(p.x * q / rho, p.y, p.z * q / rho)));
        }
        t += dist / speed;
    }
    None
}

/// One object as the truth sees it.
#[derive(Clone, Copy, Debug)]
struct Body {
    solid: Solid,
    place: Placement,
    material: usize,
}

/// A light as the truth sees it (README's table, every field spelt out).
#[derive(Clone, Copy, Debug)]
enum Lamp {
    Point {
        position: DVec3,
        radiance: DVec3,
        range: Option<f64>,
        shadows: bool,
    },
    Spot {
        position: DVec3,
        axis: DVec3,
        cos_out: f64,
        cos_in: Option<f64>,
        e: f64,
        radiance: DVec3,
        range: Option<f64>,
        shadows: bool,
    },
    Directional {
        to_light: DVec3,
        radiance: DVec3,
        shadows: bool,
    },
    /// A sphere of radiance `radiance`.
    Sphere {
        centre: DVec3,
        radius: f64,
        radiance: DVec3,
        /// Soft shadows: each direction of the cap is traced to the sphere.
        shadows: bool,
        /// A spot light's cone (axis, cos of the cutoff, cos of the inner angle, exponent): the
        /// radiance towards x times the cone's factor at x seen from the centre (README).
        cone: Option<(DVec3, f64, Option<f64>, f64)>,
    },
    /// A one-sided disc about `centre` perpendicular to `normal`, emitting to `normal`'s side.
    Disc {
        centre: DVec3,
        normal: DVec3,
        radius: f64,
        radiance: DVec3,
        /// Soft shadows: each cell is traced to.
        shadows: bool,
    },
    /// A one-sided rectangle `centre + s t + u b`, |s| ≤ half_w, |u| ≤ half_h, emitting to `normal`.
    Rect {
        centre: DVec3,
        normal: DVec3,
        t: DVec3,
        b: DVec3,
        half_w: f64,
        half_h: f64,
        radiance: DVec3,
        /// Soft shadows: each cell is traced to.
        shadows: bool,
    },
}

/// What the truth found along one camera ray.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Outgoing radiance, linear RGB.
    pub rgb: DVec3,
    /// Index of the object hit.
    pub object: usize,
    /// World-space point hit.
    pub point: DVec3,
    /// Unit world-space normal, turned to the viewer.
    pub normal: DVec3,
    /// Bit `i` set where the `i`-th shadowed light is blocked (shadow edges lie between
    /// pixels whose masks differ).
    pub shadowed: u64,
    /// The area lights' quadrature error, estimated per channel of `rgb` (linear): a third of
    /// the difference between the `k × k` and `k/2 × k/2` midpoint rules (the rule's error
    /// goes as `h²`). 0 without area lights.
    pub area_error: DVec3,
}

/// A scene prepared for the independent ray-caster.
pub struct Truth {
    bodies: Vec<Body>,
    lamps: Vec<Lamp>,
    ambient: DVec3,
    materials: Vec<scene::Material>,
    blinn: bool,
    /// The sample positions in a pixel, from its upper-left corner (MSAA 1: the centre; 4:
    /// Vulkan's standard locations, see [`raster::MSAA4`]).
    samples: Vec<(f64, f64)>,
    background: DVec3,
    eye: DVec3,
    forward: DVec3,
    right: DVec3,
    up: DVec3,
    tan_half: f64,
    near: f64,
    far: f64,
    width: u32,
    height: u32,
}

/// Smooth range window `clamp(1 − (d/range)⁴, 0, 1)²` (README, "Only the effects a scene calls for").
fn window(d: f64, range: Option<f64>) -> f64 {
    match range {
        None => 1.0,
        Some(range) => (1.0 - (d / range).powi(4)).clamp(0.0, 1.0).powi(2),
    }
}

impl Truth {
    /// The camera of a scene shade parsed, and nothing else: what `tests/oracle.rs` needs
    /// (camera rays at the positions it computes; its expected values are closed forms it
    /// writes itself). A truth that judges a scene is made with [`Truth::from_scene`].
    pub fn new(scene: &shade::Scene) -> Option<Truth> {
        let cam = &scene.camera;
        let camera = scene::Camera {
            eye: cam.eye,
            target: cam.target,
            up: cam.up,
            fov_y_deg: cam.fov_y_deg,
            near: cam.near,
            far: cam.far,
        };
        Some(Truth::with_camera(camera, scene.output.width, scene.output.height))
    }

    fn with_camera(cam: scene::Camera, width: u32, height: u32) -> Truth {
        let forward = (cam.target - cam.eye).normalize();
        let right = forward.cross(cam.up).normalize();
        Truth {
            bodies: vec![],
            lamps: vec![],
            ambient: DVec3::ZERO,
            materials: vec![],
            blinn: false,
            samples: vec![(0.5, 0.5)],
            background: DVec3::ZERO,
            eye: cam.eye,
            forward,
            right,
            up: right.cross(forward),
            tan_half: (cam.fov_y_deg / 2.0).to_radians().tan(),
            near: cam.near,
            far: cam.far,
            width,
            height,
        }
    }

    /// Prepares `scene` (read by [`scene`]), or `None` where it holds what the analytic
    /// truth does not model: meshes, textures, non-opaque materials, error budgets.
    pub fn from_scene(scene: &scene::Scene) -> Option<Truth> {
        if scene.light_error != 0.0 || scene.max_error != 0.0 {
            return None;
        }
        if scene.materials.iter().any(|m| m.base.is_some() || m.emissive_map.is_some()) {
            return None;
        }
        if scene.materials.iter().any(|m| m.alpha != Alpha::Opaque) {
            return None;
        }
        let mut bodies = vec![];
        for o in &scene.objects {
            let solid = match o.shape {
                Shape::Sphere { radius, .. } => Solid::Sphere(radius),
                Shape::Plane { size } => Solid::Plane(size),
                Shape::Cube { size } => Solid::Cube(size),
                Shape::Torus { major, minor, .. } => Solid::Torus(major, minor),
                Shape::Mesh(_) => return None,
            };
            let (t, rot, s) = o.trs?;
            let place = Placement { r: rotation(rot), s, t };
            bodies.push(Body { solid, place, material: o.material });
        }
        let mut ambient = DVec3::ZERO;
        let mut lamps = vec![];
        for light in &scene.lights {
            lamps.push(match *light {
                Light::Ambient { radiance } => {
                    ambient += radiance;
                    continue;
                }
                Light::Point { position, radiance, range, shadows } => {
                    Lamp::Point { position, radiance, range, shadows: shadows.is_some() }
                }
                Light::Spot { position, direction, cutoff_deg, inner_deg, exponent, radiance, range, shadows } => {
                    Lamp::Spot {
                        position,
                        axis: direction.normalize(),
                        cos_out: cutoff_deg.to_radians().cos(),
                        cos_in: inner_deg.map(|d| d.to_radians().cos()),
                        e: exponent,
                        radiance,
                        range,
                        shadows: shadows.is_some(),
                    }
                }
                Light::Directional { direction, radiance, shadows } => {
                    Lamp::Directional { to_light: -direction.normalize(), radiance, shadows: shadows.is_some() }
                }
                Light::Sphere { position, radius, radiance, shadows } => {
                    Lamp::Sphere { centre: position, radius, radiance, shadows, cone: None }
                }
                Light::SpotSphere {
                    position,
                    direction,
                    cutoff_deg,
                    inner_deg,
                    exponent,
                    radius,
                    radiance,
                    shadows,
                } => {
                    let cone = Some((
                        direction.normalize(),
                        cutoff_deg.to_radians().cos(),
                        inner_deg.map(|d| d.to_radians().cos()),
                        exponent,
                    ));
                    Lamp::Sphere { centre: position, radius, radiance, shadows, cone }
                }
                Light::Rect { position, direction, tangent, width, height, radiance, shadows } => {
                    let normal = direction.normalize();
                    let t = (tangent - normal * normal.dot(tangent)).normalize();
                    let b = normal.cross(t);
                    let (half_w, half_h) = (width / 2.0, height / 2.0);
                    Lamp::Rect { centre: position, normal, t, b, half_w, half_h, radiance, shadows }
                }
                Light::Disc { position, direction, radius, radiance, shadows } => {
                    Lamp::Disc { centre: position, normal: direction.normalize(), radius, radiance, shadows }
                }
            });
        }
        let mut t = Truth::with_camera(scene.camera, scene.width, scene.height);
        t.bodies = bodies;
        t.lamps = lamps;
        t.ambient = ambient;
        t.materials = scene.materials.clone();
        t.blinn = scene.blinn;
        t.samples = if scene.msaa == 4 { raster::MSAA4.to_vec() } else { vec![(0.5, 0.5)] };
        t.background = scene.background;
        Some(t)
    }

    /// The unit camera ray through the image point `(px, py)` in pixels (row 0 at the top).
    pub fn ray(&self, px: f64, py: f64) -> DVec3 {
        let aspect = self.width as f64 / self.height as f64;
        let x = (2.0 * px / self.width as f64 - 1.0) * self.tan_half * aspect;
        let y = (1.0 - 2.0 * py / self.height as f64) * self.tan_half;
        (self.forward + self.right * x + self.up * y).normalize()
    }

    /// Nearest body along `origin + t dir` with `t` in `(t_min, t_max)`: (t, body, world normal).
    fn nearest(&self, origin: DVec3, dir: DVec3, t_min: f64, t_max: f64) -> Option<(f64, usize, DVec3)> {
        let mut best: Option<(f64, usize, DVec3)> = None;
        for (i, b) in self.bodies.iter().enumerate() {
            let o = b.place.to_object(origin);
            let d = b.place.dir_to_object(dir);
            if let Some((t, n)) = b.solid.hit(o, d, t_min) {
                if t < t_max && best.is_none_or(|(bt, _, _)| t < bt) {
                    best = Some((t, i, b.place.normal_to_world(n)));
                }
            }
        }
        best
    }

    /// Radiance at the pixel position `(px, py)` (a pixel's centre is `(i + ½, j + ½)`).
    pub fn sample(&self, px: f64, py: f64) -> Option<Sample> {
        let dir = self.ray(px, py);
        let cos = dir.dot(self.forward);
        let (t, object, normal) = self.nearest(self.eye, dir, self.near / cos, self.far / cos)?;
        let point = self.eye + dir * t;
        let v = -dir;
        let n = if normal.dot(v) < 0.0 { -normal } else { normal };
        let m = &self.materials[self.bodies[object].material];
        let mut rgb = m.emissive + m.ambient * self.ambient;
        let mut shadowed = 0;
        let mut area_error = DVec3::ZERO;
        for (i, lamp) in self.lamps.iter().enumerate() {
            if let Lamp::Rect { .. } | Lamp::Sphere { .. } | Lamp::Disc { .. } = lamp {
                let (fine, coarse) = (self.area_term(lamp, m, point, n, v, 1), self.area_term(lamp, m, point, n, v, 2));
                rgb += fine;
                area_error += (fine - coarse).abs() / 3.0;
                continue;
            }
            let (l, radiance, reach, shadows) = self.incident(lamp, point);
            let n_dot_l = n.dot(l);
            if n_dot_l <= 0.0 || radiance == DVec3::ZERO {
                continue; // no diffuse, and the specular gate: no specular either
            }
            if shadows && self.blocked(point, normal, l, reach) {
                shadowed |= 1 << i.min(63);
                continue;
            }
            let lobe = if m.specular == DVec3::ZERO {
                0.0
            } else if self.blinn {
                let h = (l + v).normalize();
                n.dot(h).max(0.0).powf(m.shininess)
            } else {
                let r = n * (2.0 * n_dot_l) - l;
                v.dot(r).max(0.0).powf(m.shininess)
            };
            rgb += radiance * (m.diffuse * n_dot_l + m.specular * lobe);
        }
        Some(Sample {
            rgb: rgb.clamp(DVec3::ZERO, DVec3::splat(65504.0)),
            object,
            point,
            normal: n,
            shadowed,
            area_error,
        })
    }

    /// An area light's `L (R_d ∫ max(cos θ, 0) dω + R_s ∫ [n·l > 0] lobe dω)` at `x` by the midpoint
    /// rule on a grid of `k / coarsen` cells a side, `k` fine enough for the lobe (8 cells across its
    /// width `√(2/(α + 1))` rad as seen from the light, 64 to 512): a rect over its area
    /// (`dω = cos θ′ dA / d²`; shadowed, each cell's centre traced to, `k` = 512), a sphere over its cap's solid angle (cells even in `cos` from the
    /// cap's axis and in the angle around it, each `dω = 2π(1 − cos σ) / k²`; a shadowed sphere
    /// traces each cell's direction to the sphere and drops the blocked ones, with `k` = 512).
    fn area_term(&self, lamp: &Lamp, m: &scene::Material, x: DVec3, n: DVec3, v: DVec3, coarsen: usize) -> DVec3 {
        let lobe_width = (2.0 / (m.shininess + 1.0)).sqrt();
        let lobe = |l: DVec3, cos_surface: f64| {
            let base = if self.blinn { n.dot((l + v).normalize()) } else { v.dot(n * (2.0 * cos_surface) - l) };
            if m.shininess == 0.0 { 1.0 } else { base.max(0.0).powf(m.shininess) }
        };
        let (mut diffuse, mut specular) = (0.0, 0.0);
        let mut add = |l: DVec3, solid_angle: f64| {
            let cos_surface = n.dot(l);
            if cos_surface > 0.0 {
                diffuse += cos_surface * solid_angle;
                if m.specular != DVec3::ZERO {
                    specular += lobe(l, cos_surface) * solid_angle;
                }
            }
        };
        let radiance = match *lamp {
            Lamp::Rect { centre, normal, t, b, half_w, half_h, radiance, shadows } => {
                let height = (x - centre).dot(normal);
                if height <= 0.0 {
                    return DVec3::ZERO;
                }
                let cells = 8.0 * 2.0 * half_w.max(half_h) / (height * lobe_width);
                // A shadow's edge across the light is a step: the finest cells (see the sphere's).
                let fewest = if shadows { 512 } else { 64 };
                let k = (cells.ceil() as usize).clamp(fewest, 512).div_ceil(2) * 2 / coarsen;
                let cell = 4.0 * half_w * half_h / (k * k) as f64;
                for i in 0..k {
                    for j in 0..k {
                        let s = ((i as f64 + 0.5) / k as f64 * 2.0 - 1.0) * half_w;
                        let u = ((j as f64 + 0.5) / k as f64 * 2.0 - 1.0) * half_h;
                        let to = centre + t * s + b * u - x;
                        let d2 = to.length_squared();
                        let l = to / d2.sqrt();
                        let cos_light = -l.dot(normal);
                        let hidden = || shadows && n.dot(l) > 0.0 && self.blocked(x, n, l, d2.sqrt());
                        if cos_light > 0.0 && !hidden() {
                            add(l, cos_light * cell / d2);
                        }
                    }
                }
                radiance
            }
            Lamp::Disc { centre, normal, radius, radiance, shadows } => {
                let height = (x - centre).dot(normal);
                if height <= 0.0 {
                    return DVec3::ZERO;
                }
                let cells = 8.0 * 2.0 * radius / (height * lobe_width);
                let fewest = if shadows { 512 } else { 64 };
                let k = (cells.ceil() as usize).clamp(fewest, 512).div_ceil(2) * 2 / coarsen;
                // k rings of equal area by k sectors: every cell's area π R² / k².
                let cell = std::f64::consts::PI * radius * radius / (k * k) as f64;
                let (t, b) = normal.any_orthonormal_pair();
                for i in 0..k {
                    let s = radius * ((i as f64 + 0.5) / k as f64).sqrt();
                    for j in 0..k {
                        let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / k as f64;
                        let to = centre + (t * phi.cos() + b * phi.sin()) * s - x;
                        let d2 = to.length_squared();
                        let l = to / d2.sqrt();
                        let cos_light = -l.dot(normal);
                        let hidden = || shadows && n.dot(l) > 0.0 && self.blocked(x, n, l, d2.sqrt());
                        if cos_light > 0.0 && !hidden() {
                            add(l, cos_light * cell / d2);
                        }
                    }
                }
                radiance
            }
            Lamp::Sphere { centre, radius, radiance, shadows, cone } => {
                // Outside its cone, nothing arrives.
                let radiance = radiance * cone.map_or(1.0, |c| cone_factor(c, (x - centre).normalize()));
                let to = centre - x;
                let d = to.length();
                // Inside the sphere: every direction of the hemisphere sees it.
                let (axis, cos_sigma) =
                    if d > radius { (to / d, (1.0 - (radius / d).powi(2)).sqrt()) } else { (n, -1.0) };
                let sigma = cos_sigma.acos();
                let cells = 8.0 * sigma / lobe_width;
                // A shadow's edge across the cap is a step: finer cells (the midpoint rule's error
                // there falls as 1/k, not 1/k²).
                let fewest = if shadows { 512 } else { 64 };
                let k = (cells.ceil() as usize).clamp(fewest, 512).div_ceil(2) * 2 / coarsen;
                let cell = 2.0 * std::f64::consts::PI * (1.0 - cos_sigma) / (k * k) as f64;
                let (t, b) = axis.any_orthonormal_pair();
                for i in 0..k {
                    let c = 1.0 - (1.0 - cos_sigma) * (i as f64 + 0.5) / k as f64;
                    let s = (1.0 - c * c).max(0.0).sqrt();
                    // Where a direction of this ring meets the sphere: d c − √(r² − d² s²).
                    let reach = d * c - (radius * radius - d * d * s * s).max(0.0).sqrt();
                    for j in 0..k {
                        let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / k as f64;
                        let l = axis * c + (t * phi.cos() + b * phi.sin()) * s;
                        if !(shadows && n.dot(l) > 0.0 && self.blocked(x, n, l, reach)) {
                            add(l, cell);
                        }
                    }
                }
                radiance
            }
            _ => return DVec3::ZERO,
        };
        radiance * (m.diffuse * diffuse + m.specular * specular)
    }

    /// `(l, att · L, distance to the light, casts shadows)` at `x` (README's light table).
    fn incident(&self, lamp: &Lamp, x: DVec3) -> (DVec3, DVec3, f64, bool) {
        match *lamp {
            Lamp::Point { position, radiance, range, shadows } => {
                let d = position.distance(x);
                ((position - x) / d, radiance * (window(d, range) / (d * d)), d, shadows)
            }
            Lamp::Spot { position, axis, cos_out, cos_in, e, radiance, range, shadows } => {
                let d = position.distance(x);
                let l = (position - x) / d;
                let cone = cone_factor((axis, cos_out, cos_in, e), -l);
                (l, radiance * (cone * window(d, range) / (d * d)), d, shadows)
            }
            Lamp::Directional { to_light, radiance, shadows } => (to_light, radiance, f64::INFINITY, shadows),
            Lamp::Rect { .. } | Lamp::Sphere { .. } | Lamp::Disc { .. } => (DVec3::ZERO, DVec3::ZERO, 0.0, false),
        }
    }

    /// Whether a body lies between `x` and the light (`reach` away along `l`).
    fn blocked(&self, x: DVec3, normal: DVec3, l: DVec3, reach: f64) -> bool {
        let eps = 1e-7 * (1.0 + x.abs().max_element());
        let side = if normal.dot(l) >= 0.0 { normal } else { -normal };
        let origin = x + side * eps;
        self.nearest(origin, l, eps, reach - 2.0 * eps).is_some()
    }

    /// Image size in pixels.
    pub fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }
}

/// README's spot cone at direction `dir` (unit, away from the light): `cos^e φ` inside the
/// cutoff, times the soft edge `t²` (t linear in cos φ from the cutoff to the inner angle).
fn cone_factor((axis, cos_out, cos_in, e): (DVec3, f64, Option<f64>, f64), dir: DVec3) -> f64 {
    let cos_phi = dir.dot(axis);
    let edge = match cos_in {
        Some(cos_in) if cos_in > cos_out => ((cos_phi - cos_out) / (cos_in - cos_out)).clamp(0.0, 1.0).powi(2),
        _ => 1.0,
    };
    if cos_phi >= cos_out { cos_phi.max(0.0).powf(e) * edge } else { 0.0 }
}

/// The truth at every pixel of the scene's image, row-major from the top: what the pixel
/// centre's ray hits (or, where it misses, the first sample's that hits; `None` where no
/// sample hits), with `rgb` the mean over the pixel's samples (a sample that misses counts
/// as the background).
pub fn image(truth: &Truth) -> Vec<Option<Sample>> {
    use rayon::prelude::*;
    let (w, h) = truth.size();
    (0..w * h)
        .into_par_iter()
        .map(|i| {
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            let samples: Vec<Option<Sample>> =
                truth.samples.iter().map(|&(sx, sy)| truth.sample(x + sx, y + sy)).collect();
            let mut seen = truth.sample(x + 0.5, y + 0.5).or_else(|| samples.iter().flatten().next().copied())?;
            let sum: DVec3 = samples.iter().map(|s| s.map_or(truth.background, |s| s.rgb)).sum();
            seen.rgb = sum / truth.samples.len() as f64;
            Some(seen)
        })
        .collect()
}

/// Pixels whose 3×3 neighbourhood hits the same object with the same shadowed lights:
/// away from silhouettes, occlusion edges and shadow edges.
pub fn interior(samples: &[Option<Sample>], width: u32) -> Vec<bool> {
    let (w, h) = (width as i64, samples.len() as i64 / width as i64);
    let key =
        |x: i64, y: i64| samples[(y.clamp(0, h - 1) * w + x.clamp(0, w - 1)) as usize].map(|s| (s.object, s.shadowed));
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let centre = key(x, y);
            centre.is_some() && (-1..=1).all(|dy| (-1..=1).all(|dx| key(x + dx, y + dy) == centre))
        })
        .collect()
}

/// The truth of a scene shade holds in memory (one it generated: the error budget's proof
/// scenes), at MSAA 1 and without a budget (which [`Truth::from_scene`] refuses): the scene
/// written as its TOML file — the text a user would write — and read back by the truth's own
/// parser. Its frame and, per pixel, the object seen (`u32::MAX` for none); `None` where the
/// truth does not model the scene.
pub fn judge(scene: &shade::Scene) -> Option<(shade::Frame, Vec<u32>)> {
    let mut s = scene.clone();
    (s.output.msaa, s.output.max_error) = (1, 0.0);
    let text = shade::scene::edit::to_toml(&s).ok()?;
    let desc = scene::Scene::from_toml(&text, &s.name, std::path::Path::new("assets/scenes"));
    let samples = image(&Truth::from_scene(&desc)?);
    let ids = samples.iter().map(|p| p.map_or(u32::MAX, |p| p.object as u32)).collect();
    Some((frame(&samples, desc.width, desc.background), ids))
}

/// The truth as a frame (alpha 1 where a ray hits, the background elsewhere).
pub fn frame(samples: &[Option<Sample>], width: u32, background: DVec3) -> shade::Frame {
    let pixels = samples
        .iter()
        .map(|s| match s {
            Some(s) => [s.rgb.x as f32, s.rgb.y as f32, s.rgb.z as f32, 1.0],
            None => [background.x as f32, background.y as f32, background.z as f32, 0.0],
        })
        .collect();
    shade::Frame { width, height: samples.len() as u32 / width, pixels }
}
