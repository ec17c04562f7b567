//! Scene parser and validator: any bytes give a scene or an error, never a panic.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = shade::Scene::from_toml_str(text, "fuzz.toml", "fuzz");
    }
});
