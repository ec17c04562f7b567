//! Value checks on a [`Scene`]: every problem found, each naming its field.

use super::{Light, Scene, Shape};
use crate::error::{Error, FieldError, Result};
use crate::lighting::constants::{
    MAX_CASCADES, MAX_DIRECTIONAL_LIGHTS, MAX_DISC_LIGHTS, MAX_LIGHTS_PER_KIND, MAX_RECT_LIGHTS, MAX_SHADOW_RESOLUTION,
    MAX_SHADOW_SOFTNESS, MAX_SHADOW_VIEWS, MAX_SPHERE_LIGHTS, MIN_SHADOW_RESOLUTION,
};
use glam::DVec3;

/// Largest image side accepted before asking the adapter (wgpu's default 2-D limit).
pub const MAX_IMAGE_SIDE: u32 = 8192;
/// Largest tessellation (segments or rings) accepted for procedural shapes.
pub const MAX_TESSELLATION: u32 = 4096;

/// Collects field errors under a path prefix.
struct Checker {
    errors: Vec<FieldError>,
}

/// A field's name, built only where the field fails (a scene of 100 000 lights names none).
trait Field {
    fn name(self) -> String;
}

impl Field for String {
    fn name(self) -> String {
        self
    }
}

impl Field for &str {
    fn name(self) -> String {
        self.to_string()
    }
}

impl<F: FnOnce() -> String> Field for F {
    fn name(self) -> String {
        self()
    }
}

const NOT_FINITE: &str = "must be finite (no NaN or infinity)";

impl Checker {
    fn fail(&mut self, field: impl Field, message: impl Into<String>) {
        self.errors.push(FieldError::new(field.name(), message));
    }

    fn finite_vec(&mut self, field: impl Field, v: DVec3) -> bool {
        let ok = v.is_finite();
        if !ok {
            self.fail(field, NOT_FINITE);
        }
        ok
    }

    fn colour(&mut self, field: impl Field, v: DVec3) {
        if !v.is_finite() {
            self.fail(field, NOT_FINITE);
        } else if v.min_element() < 0.0 {
            self.fail(field, "colour components must be >= 0");
        }
    }

    fn direction(&mut self, field: impl Field, v: DVec3) {
        if !v.is_finite() {
            self.fail(field, NOT_FINITE);
        } else if v.length_squared() < 1e-24 {
            self.fail(field, "must not be the zero vector");
        }
    }

    fn number(&mut self, field: impl Field, x: f64, min: f64, min_inclusive: bool, max: f64) {
        let above = if min_inclusive { x >= min } else { x > min };
        if !x.is_finite() {
            self.fail(field, NOT_FINITE);
        } else if !above || x > max {
            let open = if min_inclusive { "[" } else { "(" };
            let range = if max == f64::MAX { format!("{}{min}, ∞)", open) } else { format!("{open}{min}, {max}]") };
            self.fail(field, format!("{x} is out of range {range}"));
        }
    }

    fn tessellation(&mut self, field: impl Field, n: u32, min: u32) {
        if !(min..=MAX_TESSELLATION).contains(&n) {
            self.fail(field, format!("{n} is out of range [{min}, {MAX_TESSELLATION}]"));
        }
    }
}

impl Scene {
    /// Checks every value; `Err` lists all problems, naming each field.
    pub fn validate(&self) -> Result<()> {
        let errors = self.check();
        if errors.is_empty() { Ok(()) } else { Err(Error::InvalidScene { file: format!("<{}>", self.name), errors }) }
    }

    /// Every problem with the scene's values, in file order.
    pub fn check(&self) -> Vec<FieldError> {
        crate::counters::bump(crate::counters::Counter::Validate);
        let mut c = Checker { errors: Vec::new() };
        self.check_output(&mut c);
        self.check_camera(&mut c);
        for m in &self.materials {
            let p = |f: &str| format!("materials.{}.{f}", m.name);
            c.number(p("opacity"), m.opacity, 0.0, true, 1.0);
            if let super::AlphaMode::Mask { cutoff } = m.alpha {
                c.number(p("alpha_cutoff"), cutoff, 0.0, true, 1.0);
            }
            let m = &m.material;
            c.colour(p("ambient"), m.ambient);
            c.colour(p("diffuse"), m.diffuse);
            c.colour(p("specular"), m.specular);
            c.colour(p("emissive"), m.emissive);
            c.number(p("shininess"), m.shininess, 0.0, true, f64::MAX);
        }
        for (i, light) in self.lights.iter().enumerate() {
            check_light(&mut c, i, light);
        }
        self.check_light_counts(&mut c);
        for (i, o) in self.objects.iter().enumerate() {
            self.check_object(&mut c, i, o);
        }
        c.errors
    }

    fn check_output(&self, c: &mut Checker) {
        let o = &self.output;
        for (field, v) in [("output.width", o.width), ("output.height", o.height)] {
            if !(1..=MAX_IMAGE_SIDE).contains(&v) {
                c.fail(field, format!("{v} is out of range [1, {MAX_IMAGE_SIDE}]"));
            }
        }
        if o.msaa != 1 && o.msaa != 4 {
            c.fail("output.msaa", format!("{} samples are not supported: use 1 or 4", o.msaa));
        }
        c.colour("output.background", o.background);
        c.number("output.light_error", o.light_error, 0.0, true, f64::MAX);
        c.number("output.max_error", o.max_error, 0.0, true, f64::MAX);
        let ev = crate::output::display::MAX_EXPOSURE_EV;
        c.number("output.exposure", o.exposure, -ev, true, ev);
    }

    fn check_camera(&self, c: &mut Checker) {
        let cam = &self.camera;
        let eye_ok = c.finite_vec("camera.eye", cam.eye);
        let target_ok = c.finite_vec("camera.target", cam.target);
        let up_ok = c.finite_vec("camera.up", cam.up);
        let view = cam.target - cam.eye;
        if up_ok && cam.up.length_squared() < 1e-24 {
            c.fail("camera.up", "must not be the zero vector");
        } else if eye_ok && target_ok && view.length_squared() < 1e-24 {
            c.fail("camera.target", "must differ from camera.eye");
        } else if eye_ok && target_ok && up_ok && view.normalize().cross(cam.up.normalize_or_zero()).length() < 1e-6 {
            c.fail("camera.up", "must not be parallel to the view direction (target - eye)");
        }
        c.number("camera.fov_y", cam.fov_y_deg, 0.0, false, 179.0);
        c.number("camera.near", cam.near, 0.0, false, f64::MAX);
        if cam.far.is_finite() && cam.near.is_finite() && cam.far <= cam.near {
            c.fail("camera.far", format!("{} must be greater than camera.near ({})", cam.far, cam.near));
        } else {
            c.number("camera.far", cam.far, 0.0, false, f64::MAX);
        }
    }

    fn check_light_counts(&self, c: &mut Checker) {
        let views: u32 = self.lights.iter().map(Light::shadow_views).sum();
        if views > MAX_SHADOW_VIEWS {
            c.fail(
                "lights",
                format!(
                    "the shadowed lights need {views} shadow views, more than the capacity of {MAX_SHADOW_VIEWS} \
                     (a spot light takes 1, a directional light 1 per cascade, a point, sphere, rect or disc light or a spot light wider than 60° takes 6)"
                ),
            );
        }
        let count = |kind: fn(&Light) -> bool| self.lights.iter().filter(|l| kind(l)).count();
        for (kind, n, max) in [
            ("point", count(|l| matches!(l, Light::Point { .. })), MAX_LIGHTS_PER_KIND),
            ("spot", count(|l| matches!(l, Light::Spot { .. }) && !l.is_area()), MAX_LIGHTS_PER_KIND),
            ("directional", count(|l| matches!(l, Light::Directional { .. })), MAX_DIRECTIONAL_LIGHTS),
            ("rect", count(|l| matches!(l, Light::Rect { .. })), MAX_RECT_LIGHTS),
            ("disc", count(|l| matches!(l, Light::Disc { .. })), MAX_DISC_LIGHTS),
            (
                "sphere (point or spot with a radius)",
                count(|l| l.is_area() && !matches!(l, Light::Rect { .. } | Light::Disc { .. })),
                MAX_SPHERE_LIGHTS,
            ),
        ] {
            if n > max as usize {
                c.fail("lights", format!("{n} {kind} lights exceed the capacity of {max}"));
            }
        }
    }

    fn check_object(&self, c: &mut Checker, index: usize, o: &super::Object) {
        let p = |f: &str| format!("objects[{index}].{f}");
        match o.shape {
            Shape::Sphere { radius, segments, rings } => {
                c.number(p("radius"), radius, 0.0, false, f64::MAX);
                c.tessellation(p("segments"), segments, 3);
                c.tessellation(p("rings"), rings, 2);
            }
            Shape::Plane { size } | Shape::Cube { size } => c.number(p("size"), size, 0.0, false, f64::MAX),
            Shape::Mesh { .. } => {}
            Shape::Torus { major, minor, segments, rings } => {
                c.number(p("major"), major, 0.0, false, f64::MAX);
                c.number(p("minor"), minor, 0.0, false, f64::MAX);
                c.tessellation(p("segments"), segments, 3);
                c.tessellation(p("rings"), rings, 3);
            }
        }
        if o.material >= self.materials.len() {
            c.fail(p("material"), format!("material index {} does not exist", o.material));
        } else if o.shading == super::Shading::Raycast {
            if !matches!(o.shape, Shape::Sphere { .. }) {
                c.fail(p("shading"), "\"raycast\" draws spheres only");
            }
            let m = &self.materials[o.material];
            if m.maps.base_color.is_some() || m.maps.emissive.is_some() {
                c.fail(p("shading"), "a ray-cast sphere has no texture coordinates: its material must be untextured");
            }
        }
        let t = &o.transform;
        c.finite_vec(p("translate"), t.translate);
        c.finite_vec(p("rotate"), t.rotate_deg);
        if c.finite_vec(p("scale"), t.scale) && t.scale.abs().min_element() == 0.0 {
            c.fail(p("scale"), "must not be zero on any axis");
        }
    }
}

fn check_light(c: &mut Checker, index: usize, light: &Light) {
    let p = |f: &'static str| move || format!("lights[{index}].{f}");
    let (color, intensity) = match light {
        Light::Ambient { color, intensity } => (color, intensity),
        Light::Point { position, color, intensity, range, .. } => {
            c.finite_vec(p("position"), *position);
            if let Some(r) = range {
                c.number(p("range"), *r, 0.0, false, f64::MAX);
            }
            (color, intensity)
        }
        Light::Spot {
            position,
            direction,
            cutoff_deg,
            exponent,
            color,
            intensity,
            range,
            inner_cutoff_deg,
            radius,
            ..
        } => {
            c.finite_vec(p("position"), *position);
            c.number(p("radius"), *radius, 0.0, true, f64::MAX);
            if *radius > 0.0 && range.is_some() {
                c.fail(p("range"), "not used by a spot light with a radius (sphere lights have no range)");
            }
            if let Some(r) = range {
                c.number(p("range"), *r, 0.0, false, f64::MAX);
            }
            c.direction(p("direction"), *direction);
            c.number(p("cutoff"), *cutoff_deg, 0.0, false, 90.0);
            if let Some(inner) = inner_cutoff_deg {
                // An inner angle past the cutoff would be no soft edge at all: refused as a mistake.
                c.number(p("inner_cutoff"), *inner, 0.0, true, cutoff_deg.clamp(0.0, 90.0));
            }
            c.number(p("exponent"), *exponent, 0.0, true, f64::MAX);
            (color, intensity)
        }
        Light::Directional { direction, color, intensity, cascades, .. } => {
            c.direction(p("direction"), *direction);
            if !(1..=MAX_CASCADES).contains(&cascades.count) {
                c.fail(p("cascades"), format!("{} is out of range [1, {MAX_CASCADES}]", cascades.count));
            }
            if let Some(far) = cascades.far {
                c.number(p("cascade_far"), far, 0.0, false, f64::MAX);
            }
            c.number(p("cascade_split_lambda"), cascades.split_lambda, 0.0, true, 1.0);
            (color, intensity)
        }
        Light::Sphere { position, radius, color, intensity, .. } => {
            c.finite_vec(p("position"), *position);
            c.number(p("radius"), *radius, 0.0, false, f64::MAX);
            (color, intensity)
        }
        Light::Rect { position, direction, tangent, width, height, color, intensity, .. } => {
            c.finite_vec(p("position"), *position);
            c.direction(p("direction"), *direction);
            c.direction(p("tangent"), *tangent);
            let n = direction.normalize_or_zero();
            if n != DVec3::ZERO
                && tangent.is_finite()
                && (*tangent - n * n.dot(*tangent)).length_squared() < 1e-12 * tangent.length_squared()
            {
                c.fail(
                    p("tangent"),
                    "must not be parallel to the direction (it gives the width's direction in the light's plane)",
                );
            }
            c.number(p("width"), *width, 0.0, false, f64::MAX);
            c.number(p("height"), *height, 0.0, false, f64::MAX);
            (color, intensity)
        }
        Light::Disc { position, direction, radius, color, intensity, .. } => {
            c.finite_vec(p("position"), *position);
            c.direction(p("direction"), *direction);
            c.number(p("radius"), *radius, 0.0, false, f64::MAX);
            (color, intensity)
        }
    };
    if let Some(shadow) = light.shadow() {
        let (lo, hi) = (MIN_SHADOW_RESOLUTION, MAX_SHADOW_RESOLUTION);
        if !(lo..=hi).contains(&shadow.resolution) {
            c.fail(p("shadow_resolution"), format!("{} is out of range [{lo}, {hi}]", shadow.resolution));
        }
        // An area light's softness is the soft filter's reach, set by the reader.
        if shadow.softness > MAX_SHADOW_SOFTNESS && !light.is_area() {
            c.fail(p("shadow_softness"), format!("{} is out of range [0, {MAX_SHADOW_SOFTNESS}]", shadow.softness));
        }
    }
    c.colour(p("color"), *color);
    c.number(p("intensity"), *intensity, 0.0, true, f64::MAX);
}
