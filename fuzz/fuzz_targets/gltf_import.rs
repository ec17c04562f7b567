//! glTF/GLB importer, from bytes to a validated scene: never a panic, never a read
//! outside the buffers (external URIs resolve in an empty folder).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let path = std::path::Path::new("/nonexistent-fuzz-dir/model.gltf");
    if let Ok((scene, _)) = shade::scene::gltf::import_bytes(data, path, &Default::default()) {
        let _ = scene.validate();
    }
});
