//! The bad-input catalogue: malformed scene files, each with the exact error it
//! must give (file, line:column or field, what is wrong), and the CLI's behaviour
//! on them (one line per problem, non-zero exit, never a panic).
//!
//! A case whose camera is not what is wrong is built by `SceneText` (tests/common/scenes.rs):
//! it lists the faulty tables, the standard camera (`[camera]`, `eye = [0.0, 0.0, 5.0]`) is
//! filled in after the top-level keys and `[output]`, before every other table. So a line
//! number in a message counts the camera's two lines: `.light(…)`'s first line is line 4.

use shade_test_common as common;

use common::scenes::SceneText;
use std::process::Command;

/// (name, scene file text, the exact error message).
type Case = (&'static str, String, &'static str);

fn case(name: &'static str, text: impl Into<String>, expected: &'static str) -> Case {
    (name, text.into(), expected)
}

/// The cases, in a fixed order (the CLI test takes every fifth).
fn catalogue() -> Vec<Case> {
    vec![
        case(
            "toml_unclosed_table",
            r#"[camera
eye = [0,0,5]"#,
            r#"s.toml:1:8: unclosed table, expected `]`"#,
        ),
        case(
            "toml_bad_value",
            r#"[camera]
eye = [0, 0, 5"#,
            r#"s.toml:2:15: unclosed array, expected `]`"#,
        ),
        case(
            "toml_duplicate_key",
            r#"[camera]
eye = [0.0, 0.0, 5.0]
eye = [1.0, 0.0, 5.0]"#,
            r#"s.toml:3:1: duplicate key"#,
        ),
        case("toml_garbage", r#"this is not toml"#, r#"s.toml:1:6: key with no value, expected `=`"#),
        case(
            "eye_wrong_type",
            r#"[camera]
eye = "up""#,
            r#"s.toml:2:7: camera.eye: invalid type: string "up", expected an array of length 3"#,
        ),
        case(
            "eye_wrong_length",
            r#"[camera]
eye = [0, 0]"#,
            r#"s.toml:2:7: camera.eye: invalid length 2, expected an array of length 3"#,
        ),
        case(
            "width_negative",
            SceneText::new().output(r#"width = -5"#),
            r#"s.toml:2:9: output.width: invalid value: integer `-5`, expected u32"#,
        ),
        case(
            "width_float",
            SceneText::new().output(r#"width = 800.5"#),
            r#"s.toml:2:9: output.width: invalid type: floating point `800.5`, expected u32"#,
        ),
        case(
            "width_zero",
            SceneText::new().output(r#"width = 0"#),
            r#"s.toml: output.width: 0 is out of range [1, 8192]"#,
        ),
        case(
            "width_huge",
            SceneText::new().output(
                r#"width = 100000
height = 100000"#,
            ),
            r#"s.toml: output.width: 100000 is out of range [1, 8192]
s.toml: output.height: 100000 is out of range [1, 8192]"#,
        ),
        case(
            "msaa_8",
            SceneText::new().output(r#"msaa = 8"#),
            r#"s.toml: output.msaa: 8 samples are not supported: use 1 or 4"#,
        ),
        case(
            "background_negative",
            SceneText::new().output(r#"background = [-1.0, 0.0, 0.0]"#),
            r#"s.toml: output.background: colour components must be >= 0"#,
        ),
        case(
            "unknown_table",
            SceneText::new().top(
                r#"[outptu]
width = 10"#,
            ),
            r#"s.toml:1:2: outptu: unknown field `outptu`, expected one of `shading`, `specular_model`, `output`, `camera`, `materials`, `lights`, `objects` (did you mean `output`?)"#,
        ),
        case(
            "unknown_camera_field",
            r#"[camera]
eye = [0.0, 0.0, 5.0]
fov = 40"#,
            r#"s.toml:3:1: camera.fov: unknown field `fov`, expected one of `eye`, `target`, `up`, `fov_y`, `near`, `far` (did you mean `fov_y`?)"#,
        ),
        case(
            "camera_missing",
            r#"[output]
width = 10"#,
            r#"s.toml: camera: missing: a scene needs a [camera] table with an `eye`"#,
        ),
        case(
            "eye_missing",
            r#"[camera]
target = [0.0, 0.0, 0.0]"#,
            r#"s.toml: camera.eye: missing: the camera needs an eye position"#,
        ),
        case(
            "eye_nan",
            r#"[camera]
eye = [nan, 0.0, 5.0]"#,
            r#"s.toml: camera.eye: must be finite (no NaN or infinity)"#,
        ),
        case(
            "eye_inf",
            r#"[camera]
eye = [inf, 0.0, 5.0]"#,
            r#"s.toml: camera.eye: must be finite (no NaN or infinity)"#,
        ),
        case(
            "eye_equals_target",
            r#"[camera]
eye = [0.0, 0.0, 5.0]
target = [0.0, 0.0, 5.0]"#,
            r#"s.toml: camera.target: must differ from camera.eye"#,
        ),
        case(
            "up_parallel",
            r#"[camera]
eye = [0.0, 5.0, 0.0]"#,
            r#"s.toml: camera.up: must not be parallel to the view direction (target - eye)"#,
        ),
        case(
            "up_zero",
            r#"[camera]
eye = [0.0, 0.0, 5.0]
up = [0.0, 0.0, 0.0]"#,
            r#"s.toml: camera.up: must not be the zero vector"#,
        ),
        case(
            "near_after_far",
            r#"[camera]
eye = [0.0, 0.0, 5.0]
near = 10.0
far = 1.0"#,
            r#"s.toml: camera.far: 1 must be greater than camera.near (10)"#,
        ),
        case(
            "tone_map_unknown",
            SceneText::new().output(
                r#"tone_map = "filmic"
exposure = 25.0"#,
            ),
            r#"s.toml: output.tone_map: unknown tone map "filmic"; expected one of none, reinhard, aces, neutral, agx
s.toml: output.exposure: 25 is out of range [-20, 20]"#,
        ),
        case(
            "range_zero",
            SceneText::new()
                .light(
                    r#"kind = "point"
position = [0.0, 1.0, 0.0]
range = 0.0"#,
                )
                .light(
                    r#"kind = "spot"
position = [0.0, 1.0, 0.0]
direction = [0.0, -1.0, 0.0]
cutoff = 30.0
range = -1.0"#,
                ),
            r#"s.toml: lights[0].range: 0 is out of range (0, ∞)
s.toml: lights[1].range: -1 is out of range (0, ∞)"#,
        ),
        case(
            "near_zero",
            r#"[camera]
eye = [0.0, 0.0, 5.0]
near = 0.0"#,
            r#"s.toml: camera.near: 0 is out of range (0, ∞)"#,
        ),
        case(
            "fov_zero",
            r#"[camera]
eye = [0.0, 0.0, 5.0]
fov_y = 0.0"#,
            r#"s.toml: camera.fov_y: 0 is out of range (0, 179]"#,
        ),
        case(
            "fov_180",
            r#"[camera]
eye = [0.0, 0.0, 5.0]
fov_y = 180.0"#,
            r#"s.toml: camera.fov_y: 180 is out of range (0, 179]"#,
        ),
        case(
            "light_kind_typo",
            SceneText::new().light(r#"kind = "spto""#),
            r#"s.toml: lights[0].kind: unknown light kind "spto" (did you mean "spot"?); expected one of ambient, point, spot, directional, rect, disc"#,
        ),
        case(
            "light_kind_missing",
            SceneText::new().light(r#"color = [1.0, 1.0, 1.0]"#),
            r#"s.toml:3:1: lights[0]: missing field `kind`"#,
        ),
        case(
            "point_without_position",
            SceneText::new().light(r#"kind = "point""#),
            r#"s.toml: lights[0].position: missing: a point light needs a position"#,
        ),
        case(
            "point_with_cutoff",
            SceneText::new().light(
                r#"kind = "point"
position = [1.0, 1.0, 1.0]
cutoff = 20.0"#,
            ),
            r#"s.toml: lights[0].cutoff: not used by a point light"#,
        ),
        case(
            "spot_without_anything",
            SceneText::new().light(r#"kind = "spot""#),
            r#"s.toml: lights[0].position: missing: a spot light needs a position
s.toml: lights[0].direction: missing: a spot light needs a direction
s.toml: lights[0].cutoff: missing: a spot light needs a cutoff angle"#,
        ),
        case(
            "spot_cutoff_95_zero_direction",
            SceneText::new().light(
                r#"kind = "spot"
position = [0.0, 4.0, 0.0]
direction = [0.0, 0.0, 0.0]
cutoff = 95.0"#,
            ),
            r#"s.toml: lights[0].direction: must not be the zero vector
s.toml: lights[0].cutoff: 95 is out of range (0, 90]"#,
        ),
        case(
            "spot_cutoff_zero",
            SceneText::new().light(
                r#"kind = "spot"
position = [0.0, 4.0, 0.0]
direction = [0.0, -1.0, 0.0]
cutoff = 0.0"#,
            ),
            r#"s.toml: lights[0].cutoff: 0 is out of range (0, 90]"#,
        ),
        case(
            "spot_negative_exponent",
            SceneText::new().light(
                r#"kind = "spot"
position = [0.0, 4.0, 0.0]
direction = [0.0, -1.0, 0.0]
cutoff = 30.0
exponent = -2.0"#,
            ),
            r#"s.toml: lights[0].exponent: -2 is out of range [0, ∞)"#,
        ),
        case(
            "light_negative_intensity",
            SceneText::new().light(
                r#"kind = "directional"
direction = [0.0, -1.0, 0.0]
intensity = -1.0"#,
            ),
            r#"s.toml: lights[0].intensity: -1 is out of range [0, ∞)"#,
        ),
        case(
            "light_nan_colour",
            SceneText::new().light(
                r#"kind = "ambient"
color = [nan, 0.0, 0.0]"#,
            ),
            r#"s.toml: lights[0].color: must be finite (no NaN or infinity)"#,
        ),
        case(
            "range_on_ambient",
            SceneText::new().light(
                r#"kind = "ambient"
range = 3.0"#,
            ),
            r#"s.toml: lights[0].range: not used by an ambient light"#,
        ),
        case(
            "range_negative",
            SceneText::new().light(
                r#"kind = "point"
position = [0.0, 1.0, 0.0]
range = -1.0"#,
            ),
            r#"s.toml: lights[0].range: -1 is out of range (0, ∞)"#,
        ),
        case(
            "directional_zero",
            SceneText::new().light(
                r#"kind = "directional"
direction = [0.0, 0.0, 0.0]"#,
            ),
            r#"s.toml: lights[0].direction: must not be the zero vector"#,
        ),
        case(
            "unknown_light_field",
            SceneText::new().light(
                r#"kind = "point"
positon = [0.0, 1.0, 0.0]"#,
            ),
            r#"s.toml:5:1: lights[0].positon: unknown field `positon`, expected one of `kind`, `position`, `direction`, `cutoff`, `inner_cutoff`, `exponent`, `color`, `intensity`, `range`, `shadows`, `shadow_resolution`, `shadow_softness`, `cascades`, `cascade_far`, `cascade_split_lambda`, `radius`, `tangent`, `width`, `height` (did you mean `position`?)"#,
        ),
        case(
            "shininess_negative",
            SceneText::new().material("red", r#"shininess = -1.0"#),
            r#"s.toml: materials.red.shininess: -1 is out of range [0, ∞)"#,
        ),
        case(
            "material_field_typo",
            SceneText::new().material("red", r#"difuse = [1.0, 0.0, 0.0]"#),
            r#"s.toml:4:1: materials.red.difuse: unknown field `difuse`, expected one of `ambient`, `diffuse`, `specular`, `shininess`, `emissive`, `texture`, `emissive_texture`, `texture_wrap`, `texture_filter`, `opacity`, `alpha`, `alpha_cutoff`, `double_sided` (did you mean `diffuse`?)"#,
        ),
        case(
            "inner_cutoff_beyond_cutoff",
            SceneText::new().light(
                r#"kind = "spot"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]
cutoff = 30.0
inner_cutoff = 40.0"#,
            ),
            r#"s.toml: lights[0].inner_cutoff: 40 is out of range [0, 30]"#,
        ),
        case(
            "inner_cutoff_on_a_point_light",
            SceneText::new().light(
                r#"kind = "point"
position = [0.0, 2.0, 0.0]
inner_cutoff = 10.0"#,
            ),
            r#"s.toml: lights[0].inner_cutoff: not used by a point light"#,
        ),
        case(
            "shadows_on_an_ambient_light",
            SceneText::new().light(
                r#"kind = "ambient"
shadows = true"#,
            ),
            r#"s.toml: lights[0].shadows: not used by an ambient light"#,
        ),
        case(
            "shadow_resolution_too_small",
            SceneText::new().light(
                r#"kind = "directional"
direction = [0.0, -1.0, 0.0]
shadows = true
shadow_resolution = 8"#,
            ),
            r#"s.toml: lights[0].shadow_resolution: 8 is out of range [16, 8192]"#,
        ),
        case(
            "shadow_softness_too_large",
            SceneText::new().light(
                r#"kind = "spot"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]
cutoff = 30.0
shadows = true
shadow_softness = 9"#,
            ),
            r#"s.toml: lights[0].shadow_softness: 9 is out of range [0, 8]"#,
        ),
        case(
            "cascades_too_many",
            SceneText::new().light(
                r#"kind = "directional"
direction = [0.0, -1.0, 0.0]
shadows = true
cascades = 5"#,
            ),
            r#"s.toml: lights[0].cascades: 5 is out of range [1, 4]"#,
        ),
        case(
            "cascades_none",
            SceneText::new().light(
                r#"kind = "directional"
direction = [0.0, -1.0, 0.0]
cascades = 0"#,
            ),
            r#"s.toml: lights[0].cascades: 0 is out of range [1, 4]"#,
        ),
        case(
            "cascade_far_not_positive",
            SceneText::new().light(
                r#"kind = "directional"
direction = [0.0, -1.0, 0.0]
cascades = 2
cascade_far = 0.0"#,
            ),
            r#"s.toml: lights[0].cascade_far: 0 is out of range (0, ∞)"#,
        ),
        case(
            "cascade_split_lambda_past_one",
            SceneText::new().light(
                r#"kind = "directional"
direction = [0.0, -1.0, 0.0]
cascades = 2
cascade_split_lambda = 1.5"#,
            ),
            r#"s.toml: lights[0].cascade_split_lambda: 1.5 is out of range [0, 1]"#,
        ),
        case(
            "rect_light_without_a_size",
            SceneText::new().light(
                r#"kind = "rect"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]
tangent = [1.0, 0.0, 0.0]
width = 2.0"#,
            ),
            r#"s.toml: lights[0].height: missing: a rect light needs a height"#,
        ),
        case(
            "rect_light_tangent_along_its_normal",
            SceneText::new().light(
                r#"kind = "rect"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]
tangent = [0.0, 2.0, 0.0]
width = 2.0
height = 1.0"#,
            ),
            r#"s.toml: lights[0].tangent: must not be parallel to the direction (it gives the width's direction in the light's plane)"#,
        ),
        case(
            "rect_light_zero_width",
            SceneText::new().light(
                r#"kind = "rect"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]
tangent = [1.0, 0.0, 0.0]
width = 0.0
height = 1.0"#,
            ),
            r#"s.toml: lights[0].width: 0 is out of range (0, ∞)"#,
        ),
        case(
            "rect_light_with_a_softness",
            SceneText::new().light(
                r#"kind = "rect"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]
tangent = [1.0, 0.0, 0.0]
width = 2.0
height = 1.0
shadows = true
shadow_softness = 3"#,
            ),
            r#"s.toml: lights[0].shadow_softness: not used by a rect light (its size sizes the penumbra)"#,
        ),
        case(
            "disc_light_without_a_radius",
            SceneText::new().light(
                r#"kind = "disc"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]"#,
            ),
            r#"s.toml: lights[0].radius: missing: a disc light needs a radius"#,
        ),
        case(
            "disc_light_zero_radius",
            SceneText::new().light(
                r#"kind = "disc"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]
radius = 0.0"#,
            ),
            r#"s.toml: lights[0].radius: 0 is out of range (0, ∞)"#,
        ),
        case(
            "disc_light_with_a_tangent",
            SceneText::new().light(
                r#"kind = "disc"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]
tangent = [1.0, 0.0, 0.0]
radius = 0.5"#,
            ),
            r#"s.toml: lights[0].tangent: not used by a disc light"#,
        ),
        case(
            "disc_light_zero_direction",
            SceneText::new().light(
                r#"kind = "disc"
position = [0.0, 2.0, 0.0]
direction = [0.0, 0.0, 0.0]
radius = 0.5"#,
            ),
            r#"s.toml: lights[0].direction: must not be the zero vector"#,
        ),
        case(
            "disc_light_with_a_softness",
            SceneText::new().light(
                r#"kind = "disc"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]
radius = 0.5
shadows = true
shadow_softness = 3"#,
            ),
            r#"s.toml: lights[0].shadow_softness: not used by a disc light (its size sizes the penumbra)"#,
        ),
        case(
            "sphere_light_with_a_range_and_a_softness",
            SceneText::new().light(
                r#"kind = "point"
position = [0.0, 2.0, 0.0]
radius = 0.5
range = 4.0
shadows = true
shadow_softness = 2"#,
            ),
            r#"s.toml: lights[0].range: not used by a point light with a radius (sphere lights have no range)
s.toml: lights[0].shadow_softness: not used by a point light with a radius (its radius sizes the penumbra)"#,
        ),
        case(
            "sphere_light_negative_radius",
            SceneText::new().light(
                r#"kind = "point"
position = [0.0, 2.0, 0.0]
radius = -0.5"#,
            ),
            r#"s.toml: lights[0].radius: -0.5 is out of range (0, ∞)"#,
        ),
        case(
            "radius_on_a_directional_light_and_a_spot_with_a_range",
            SceneText::new()
                .light(
                    r#"kind = "directional"
direction = [0.0, -1.0, 0.0]
radius = 0.5"#,
                )
                .light(
                    r#"kind = "spot"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]
cutoff = 30.0
radius = 0.5
range = 3.0
shadow_softness = 2"#,
                ),
            r#"s.toml: lights[0].radius: not used by a directional light
s.toml: lights[1].range: not used by a spot light with a radius (sphere lights have no range)
s.toml: lights[1].shadow_softness: not used by a spot light with a radius (its radius sizes the penumbra)"#,
        ),
        case(
            "width_on_a_point_light",
            SceneText::new().light(
                r#"kind = "point"
position = [0.0, 2.0, 0.0]
width = 2.0"#,
            ),
            r#"s.toml: lights[0].width: not used by a point light"#,
        ),
        case(
            "cascades_on_a_point_light",
            SceneText::new().light(
                r#"kind = "point"
position = [0.0, 2.0, 0.0]
cascades = 2"#,
            ),
            r#"s.toml: lights[0].cascades: not used by a point light"#,
        ),
        case(
            "cascades_on_a_spot_light",
            SceneText::new().light(
                r#"kind = "spot"
position = [0.0, 2.0, 0.0]
direction = [0.0, -1.0, 0.0]
cutoff = 30.0
cascade_far = 20.0"#,
            ),
            r#"s.toml: lights[0].cascade_far: not used by a spot light"#,
        ),
        case(
            "shadows_not_a_boolean",
            SceneText::new().light(
                r#"kind = "point"
position = [0.0, 2.0, 0.0]
shadows = "yes""#,
            ),
            r#"s.toml:6:11: lights[0].shadows: invalid type: string "yes", expected a boolean"#,
        ),
        case(
            "shadow_softness_negative",
            SceneText::new().light(
                r#"kind = "point"
position = [0.0, 2.0, 0.0]
shadow_softness = -1"#,
            ),
            r#"s.toml:6:19: lights[0].shadow_softness: invalid value: integer `-1`, expected u32"#,
        ),
        case(
            "too_many_shadow_views",
            (0..43).fold(SceneText::new(), |text, x| {
                text.light(format!("kind = \"point\"\nposition = [{x}.0, 2.0, 0.0]\nshadows = true"))
            }),
            r#"s.toml: lights: the shadowed lights need 258 shadow views, more than the capacity of 256 (a spot light takes 1, a directional light 1 per cascade, a point, sphere, rect or disc light or a spot light wider than 60° takes 6)"#,
        ),
        case(
            "raycast_not_a_sphere",
            SceneText::new().object(
                r#"shape = "cube"
shading = "raycast""#,
            ),
            r#"s.toml: objects[0].shading: "raycast" draws spheres only"#,
        ),
        case(
            "texture_not_a_file",
            SceneText::new().material("red", r#"texture = "/dev/zero""#),
            r#"s.toml: materials.red.texture: "/dev/zero": not a regular file"#,
        ),
        case(
            "texture_missing",
            SceneText::new().material("red", r#"texture = "no-such-texture.png""#),
            r#"s.toml: materials.red.texture: cannot read "no-such-texture.png": No such file or directory (os error 2)"#,
        ),
        case(
            "alpha_mode_typo",
            SceneText::new().material("red", r#"alpha = "blnd""#),
            r#"s.toml: materials.red.alpha: unknown alpha mode "blnd" (did you mean "blend"?); expected one of opaque, mask, blend"#,
        ),
        case(
            "opacity_out_of_range",
            SceneText::new().material("red", r#"opacity = 1.5"#),
            r#"s.toml: materials.red.opacity: 1.5 is out of range [0, 1]"#,
        ),
        case(
            "alpha_cutoff_without_mask",
            SceneText::new().material(
                "red",
                r#"alpha = "blend"
alpha_cutoff = 0.3"#,
            ),
            r#"s.toml: materials.red.alpha_cutoff: only used with alpha = "mask""#,
        ),
        case(
            "texture_wrap_typo",
            SceneText::new().material("red", r#"texture_wrap = "clmap""#),
            r#"s.toml: materials.red.texture_wrap: unknown texture wrap "clmap" (did you mean "clamp"?); expected one of repeat, mirror, clamp"#,
        ),
        case(
            "material_nan",
            SceneText::new().material("red", r#"specular = [1.0, nan, 0.0]"#),
            r#"s.toml: materials.red.specular: must be finite (no NaN or infinity)"#,
        ),
        case(
            "shape_typo",
            SceneText::new().object(r#"shape = "sphree""#),
            r#"s.toml: objects[0].shape: unknown shape "sphree" (did you mean "sphere"?); expected one of sphere, plane, cube, torus, gltf"#,
        ),
        case(
            "shape_missing",
            SceneText::new().object(r#"radius = 1.0"#),
            r#"s.toml:3:1: objects[0]: missing field `shape`"#,
        ),
        case(
            "radius_negative",
            SceneText::new().object(
                r#"shape = "sphere"
radius = -1.0"#,
            ),
            r#"s.toml: objects[0].radius: -1 is out of range (0, ∞)"#,
        ),
        case(
            "radius_nan_and_unknown_material",
            SceneText::new().object(
                r#"shape = "sphere"
radius = nan
material = "nope""#,
            ),
            r#"s.toml: objects[0].material: no material named "nope"
s.toml: objects[0].radius: must be finite (no NaN or infinity)"#,
        ),
        case(
            "unknown_material_hint",
            SceneText::new().material("red", r#"diffuse = [1.0, 0.0, 0.0]"#).object(
                r#"shape = "sphere"
material = "rde""#,
            ),
            r#"s.toml: objects[0].material: no material named "rde" (did you mean "red"?)"#,
        ),
        case(
            "segments_millions",
            SceneText::new().object(
                r#"shape = "sphere"
segments = 3000000"#,
            ),
            r#"s.toml: objects[0].segments: 3000000 is out of range [3, 4096]"#,
        ),
        case(
            "segments_too_few",
            SceneText::new().object(
                r#"shape = "torus"
rings = 2"#,
            ),
            r#"s.toml: objects[0].rings: 2 is out of range [3, 4096]"#,
        ),
        case(
            "size_on_sphere",
            SceneText::new().object(
                r#"shape = "sphere"
size = 2.0"#,
            ),
            r#"s.toml: objects[0].size: not used by a sphere"#,
        ),
        case(
            "scale_zero",
            SceneText::new().object(
                r#"shape = "cube"
scale = [1.0, 0.0, 1.0]"#,
            ),
            r#"s.toml: objects[0].scale: must not be zero on any axis"#,
        ),
        case(
            "scale_wrong_type",
            SceneText::new().object(
                r#"shape = "cube"
scale = "big""#,
            ),
            r#"s.toml:5:9: objects[0].scale: expected a number or an array of 3 numbers"#,
        ),
        case(
            "translate_inf",
            SceneText::new().object(
                r#"shape = "plane"
translate = [inf, 0.0, 0.0]"#,
            ),
            r#"s.toml: objects[0].translate: must be finite (no NaN or infinity)"#,
        ),
        case(
            "shading_typo",
            SceneText::new().object(
                r#"shape = "plane"
shading = "gourad""#,
            ),
            r#"s.toml: objects[0].shading: unknown shading "gourad" (did you mean "gouraud"?); expected one of flat, gouraud, phong, raycast"#,
        ),
        case(
            "specular_model_typo",
            SceneText::new().top(r#"specular_model = "blin-phong""#),
            r#"s.toml: specular_model: unknown specular model "blin-phong" (did you mean "blinn-phong"?); expected one of phong, blinn-phong"#,
        ),
        case(
            "several_errors_together",
            SceneText::new()
                .output(r#"msaa = 2"#)
                .camera(
                    r#"eye = [0.0, 0.0, 5.0]
near = -1.0"#,
                )
                .light(
                    r#"kind = "spot"
position = [0.0, 4.0, 0.0]
direction = [0.0, -1.0, 0.0]
cutoff = 120.0"#,
                )
                .object(
                    r#"shape = "sphere"
radius = 0.0"#,
                ),
            r#"s.toml: output.msaa: 2 samples are not supported: use 1 or 4
s.toml: camera.near: -1 is out of range (0, ∞)
s.toml: lights[0].cutoff: 120 is out of range (0, 90]
s.toml: objects[0].radius: 0 is out of range (0, ∞)"#,
        ),
    ]
}

/// `text` with its line numbers, for a failure's report.
fn numbered(text: &str) -> String {
    text.lines().enumerate().map(|(i, l)| format!("    {:>2} | {l}\n", i + 1)).collect()
}

#[test]
fn every_malformed_scene_gives_its_exact_error() {
    let catalogue = catalogue();
    assert!(catalogue.len() >= 73, "{} cases: one was lost", catalogue.len());
    let mut wrong = Vec::new();
    for (name, text, expected) in &catalogue {
        match shade::Scene::from_toml_str(text, "s.toml", name) {
            Ok(_) => wrong.push(format!("{name}: accepted, expected: {expected}\n{}", numbered(text))),
            Err(e) if e.to_string() != *expected => {
                wrong.push(format!("{name}:\n  got:      {e}\n  expected: {expected}\n{}", numbered(text)))
            }
            Err(_) => {}
        }
    }
    assert!(wrong.is_empty(), "{} of {} cases wrong:\n{}", wrong.len(), catalogue.len(), wrong.join("\n"));
    eprintln!("{} malformed scenes, each with its exact message", catalogue.len());
}

fn shade_cli(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_shade")).args(args).output().expect("the shade binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn the_cli_prints_one_line_per_problem_and_exits_non_zero() {
    let dir = std::env::temp_dir().join(format!("shade-bad-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (name, text, expected) in catalogue().iter().step_by(5) {
        let path = dir.join(format!("{name}.toml"));
        std::fs::write(&path, text).expect("case written");
        let out = dir.join(format!("{name}.png"));
        let (code, _, stderr) =
            shade_cli(&["render", path.to_str().unwrap_or_default(), "-o", out.to_str().unwrap_or_default()]);
        assert_eq!(code, 1, "{name}: exit code");
        assert!(!stderr.contains("panicked"), "{name}: panicked: {stderr}");
        let expected = expected.replace("s.toml", &path.display().to_string());
        let lines: Vec<String> = expected.lines().map(|l| format!("error: {l}")).collect();
        assert_eq!(stderr.trim_end(), lines.join("\n"), "{name}");
        assert!(!out.exists(), "{name}: no image is written for a bad scene");
    }
}

#[test]
fn file_and_output_errors_are_one_clear_line() {
    let cases: [(&[&str], &str); 4] = [
        (
            &["render", "/nonexistent/scene.toml"],
            "error: /nonexistent/scene.toml: No such file or directory (os error 2)",
        ),
        (
            &["render", "-o", "/nonexistent-dir/out.png"],
            "error: /nonexistent-dir/out.png: No such file or directory (os error 2)",
        ),
        (&["render", "-o", "out.jpg"], "error: out.jpg: unsupported output format: use a .png or .exr file name"),
        (&["render", "--width", "0"], "error: <default>: output.width: 0 is out of range [1, 8192]"),
    ];
    for (args, expected) in cases {
        let (code, _, stderr) = shade_cli(args);
        assert_eq!(code, 1, "{args:?}");
        assert_eq!(stderr.trim_end(), expected, "{args:?}");
    }
}

#[test]
fn no_adapter_is_one_clear_line_and_no_image() {
    let out = std::env::temp_dir().join(format!("shade-no-adapter-{}.png", std::process::id()));
    // A Vulkan loader pointed at a driver that does not exist finds no adapter.
    let result = Command::new(env!("CARGO_BIN_EXE_shade"))
        .args(["render", "-o", out.to_str().unwrap_or_default()])
        .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
        .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
        .env("WGPU_BACKEND", "vulkan")
        .output()
        .expect("the shade binary runs");
    let stderr = String::from_utf8_lossy(&result.stderr);
    assert_eq!(result.status.code(), Some(3), "a device failure exits 3: {stderr}");
    let last = stderr.lines().last().unwrap_or_default();
    assert_eq!(
        last,
        "error: no GPU adapter found (Vulkan): install a Vulkan driver, e.g. `apt-get install mesa-vulkan-drivers` for the CPU driver lavapipe"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(!out.exists(), "no image without an adapter");
}

/// One light past each kind's capacity is one clear error; the capacity itself is accepted:
/// directional lights (a uniform array of `MAX_DIRECTIONAL_LIGHTS`) from a file, point and spot
/// lights (`MAX_LIGHTS_PER_KIND`, 2²⁰: a bound past what devices' storage holds, which
/// `tests/many_lights.rs` tests) on a scene built in code.
#[test]
fn lights_past_the_capacity_are_one_clear_error() {
    use shade::lighting::constants::{MAX_DIRECTIONAL_LIGHTS, MAX_LIGHTS_PER_KIND};
    let text = |n: u32| {
        let light = "kind = \"directional\"\ndirection = [0.0, -1.0, 0.0]";
        (0..n).fold(SceneText::new(), |text, _| text.light(light)).build()
    };
    let max = MAX_DIRECTIONAL_LIGHTS;
    assert!(shade::Scene::from_toml_str(&text(max), "s.toml", "d").is_ok(), "{max} directional lights fit");
    let err = shade::Scene::from_toml_str(&text(max + 1), "s.toml", "d").expect_err("one too many");
    assert_eq!(err.to_string(), format!("s.toml: lights: {} directional lights exceed the capacity of {max}", max + 1));
    let (position, direction, color) = (glam::DVec3::Y, glam::DVec3::NEG_Y, glam::DVec3::ONE);
    let point = shade::scene::Light::Point { position, color, intensity: 1.0, range: None, shadow: Default::default() };
    let spot = shade::scene::Light::Spot {
        position,
        direction,
        color,
        intensity: 1.0,
        cutoff_deg: 30.0,
        exponent: 1.0,
        range: None,
        inner_cutoff_deg: None,
        radius: 0.0,
        shadow: Default::default(),
    };
    for (kind, light) in [("point", point), ("spot", spot)] {
        let mut scene = shade::Scene::default_scene();
        scene.lights = vec![light; MAX_LIGHTS_PER_KIND as usize];
        assert!(scene.validate().is_ok(), "{MAX_LIGHTS_PER_KIND} {kind} lights fit");
        scene.lights.push(scene.lights[0].clone());
        let err = scene.validate().expect_err("one too many");
        let n = MAX_LIGHTS_PER_KIND + 1;
        let name = &scene.name;
        assert_eq!(
            err.to_string(),
            format!("<{name}>: lights: {n} {kind} lights exceed the capacity of {MAX_LIGHTS_PER_KIND}")
        );
    }
}
