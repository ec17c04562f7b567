//! Lights, materials and the Phong lighting maths (the Rust twin of `shaders/lighting.wgsl`).
//!
//! [`mod@f64`] is what the CPU references use; [`mod@f32`] computes exactly what the GPU
//! computes, for parity tests and the optional f32 reference.

pub mod constants;

pub mod f32;
pub mod f64;
pub mod ltc;

/// A light of a lighting-maths `LightSet`, by kind and index (what a shadow lookup is asked about).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum LightRef {
    /// `points[i]`.
    Point(usize),
    /// `spots[i]`.
    Spot(usize),
    /// `directionals[i]`.
    Directional(usize),
    /// `spheres[i]`.
    Sphere(usize),
    /// `rects[i]`.
    Rect(usize),
    /// `discs[i]`.
    Disc(usize),
}

/// `v` rounded to `f32`, clamped to the finite range (huge radiance stays finite).
fn finite_f32(v: glam::DVec3) -> glam::Vec3 {
    // Guards lights brighter than f32::MAX: a cast would give +inf, and inf · 0 = NaN downstream.
    let max = glam::DVec3::splat(::core::primitive::f32::MAX.into());
    v.clamp(-max, max).as_vec3()
}

impl f64::LightSet {
    /// The same lights rounded to `f32`.
    pub fn to_f32(&self) -> f32::LightSet {
        f32::LightSet {
            ambient: finite_f32(self.ambient),
            points: self
                .points
                .iter()
                .map(|p| f32::PointLight {
                    position: p.position.as_vec3(),
                    radiance: finite_f32(p.radiance),
                    range: p.range as f32,
                })
                .collect(),
            spots: self
                .spots
                .iter()
                .map(|s| f32::SpotLight {
                    position: s.position.as_vec3(),
                    axis: s.axis.as_vec3(),
                    cos_cutoff: s.cos_cutoff as f32,
                    cos_inner: s.cos_inner as f32,
                    exponent: s.exponent as f32,
                    radiance: finite_f32(s.radiance),
                    range: s.range as f32,
                })
                .collect(),
            directionals: self
                .directionals
                .iter()
                .map(|d| f32::DirectionalLight { to_light: d.to_light.as_vec3(), radiance: finite_f32(d.radiance) })
                .collect(),
            rects: self
                .rects
                .iter()
                .map(|r| f32::RectLight {
                    centre: r.centre.as_vec3(),
                    half_width: r.half_width.as_vec3(),
                    half_height: r.half_height.as_vec3(),
                    radiance: finite_f32(r.radiance),
                })
                .collect(),
            spheres: self
                .spheres
                .iter()
                .map(|s| f32::SphereLight {
                    centre: s.centre.as_vec3(),
                    radius: s.radius as f32,
                    radiance: finite_f32(s.radiance),
                    cone: f32::SphereCone {
                        axis: s.cone.axis.as_vec3(),
                        cos_cutoff: s.cone.cos_cutoff as f32,
                        cos_inner: s.cone.cos_inner as f32,
                        exponent: s.cone.exponent as f32,
                    },
                })
                .collect(),
            discs: self
                .discs
                .iter()
                .map(|d| f32::DiscLight {
                    centre: d.centre.as_vec3(),
                    normal: d.normal.as_vec3(),
                    radius: d.radius as f32,
                    radiance: finite_f32(d.radiance),
                })
                .collect(),
            shadowed_discs: self.shadowed_discs,
            shadowed_points: self.shadowed_points,
            shadowed_spots: self.shadowed_spots,
            shadowed_directionals: self.shadowed_directionals,
            shadowed_spheres: self.shadowed_spheres,
            shadowed_rects: self.shadowed_rects,
        }
    }
}

impl f64::Material {
    /// A plain Phong material: `R_a = R_d = colour`, specular `R_s`, shininess `α`, no emission.
    pub fn phong(colour: glam::DVec3, specular: glam::DVec3, shininess: ::core::primitive::f64) -> Self {
        Self { ambient: colour, diffuse: colour, specular, shininess, emissive: glam::DVec3::ZERO }
    }

    /// The same material rounded to `f32`.
    pub fn to_f32(&self) -> f32::Material {
        f32::Material {
            ambient: self.ambient.as_vec3(),
            diffuse: self.diffuse.as_vec3(),
            specular: self.specular.as_vec3(),
            shininess: self.shininess as f32,
            emissive: self.emissive.as_vec3(),
        }
    }
}
