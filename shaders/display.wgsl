// Display transform: exposure and tone maps, function by function the twins of those of
// the same name in src/output/display.rs (which states each formula and its source).
// The constants (MAX_DISPLAY_INPUT, AGX_*, NEUTRAL_*, TONE_*) are generated from that file.

fn tone_reinhard(x: vec3<f32>) -> vec3<f32> {
    return x / (vec3<f32>(1.0) + x);
}

fn tone_aces(x: vec3<f32>) -> vec3<f32> {
    return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), vec3<f32>(0.0), vec3<f32>(1.0));
}

fn tone_neutral(c_in: vec3<f32>) -> vec3<f32> {
    let m = min(c_in.x, min(c_in.y, c_in.z));
    var offset = 0.04;
    if m < 0.08 {
        offset = m - 6.25 * m * m;
    }
    let c = c_in - offset;
    let peak = max(c.x, max(c.y, c.z));
    if peak < NEUTRAL_START {
        return c;
    }
    let d = 1.0 - NEUTRAL_START;
    let new_peak = 1.0 - d * d / (peak + d - NEUTRAL_START);
    let scaled = c * (new_peak / peak);
    let g = 1.0 - 1.0 / (NEUTRAL_DESATURATION * (peak - new_peak) + 1.0);
    return mix(scaled, vec3<f32>(new_peak), g);
}

fn agx_curve(x: vec3<f32>) -> vec3<f32> {
    var y = vec3<f32>(AGX_CURVE[6]);
    for (var k = 5; k >= 0; k--) {
        y = y * x + AGX_CURVE[k];
    }
    return y;
}

fn tone_agx(c: vec3<f32>) -> vec3<f32> {
    let v = AGX_INSET * c;
    let l = clamp(log2(max(v, vec3<f32>(1e-10))), vec3<f32>(AGX_MIN_EV), vec3<f32>(AGX_MAX_EV));
    let t = (l - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV);
    let y = max(AGX_OUTSET * agx_curve(t), vec3<f32>(0.0));
    return pow(y, vec3<f32>(2.2));
}

fn display_transform(c: vec3<f32>, scale: f32, op: u32) -> vec3<f32> {
    let x = min(max(c * scale, vec3<f32>(0.0)), vec3<f32>(MAX_DISPLAY_INPUT));
    switch op {
        case TONE_REINHARD: {
            return tone_reinhard(x);
        }
        case TONE_ACES: {
            return tone_aces(x);
        }
        case TONE_NEUTRAL: {
            return tone_neutral(x);
        }
        case TONE_AGX: {
            return tone_agx(x);
        }
        default: {
            return x;
        }
    }
}
