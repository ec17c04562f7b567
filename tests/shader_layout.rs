//! Every Rust GPU-layout struct matches its WGSL struct (size and member offsets)
//! as naga lays it out; no GPU needed.

use shade::gpu::layout::*;
use shade::shader;

fn check<T: GpuLayout>(module: &naga::Module) {
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(T::WGSL_NAME))
        .unwrap_or_else(|| panic!("WGSL has no struct {}", T::WGSL_NAME));
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("{} is not a struct in WGSL", T::WGSL_NAME)
    };
    assert_eq!(*span as usize, std::mem::size_of::<T>(), "size of {}", T::WGSL_NAME);
    let wgsl: Vec<(String, usize)> =
        members.iter().map(|m| (m.name.clone().unwrap_or_default(), m.offset as usize)).collect();
    let rust: Vec<(String, usize)> = T::members().into_iter().map(|(n, o)| (n.to_owned(), o)).collect();
    assert_eq!(rust, wgsl, "members of {} (Rust vs WGSL)", T::WGSL_NAME);
}

#[test]
fn rust_and_wgsl_layouts_agree() {
    let (module, _) = shader::validate("forward", &shader::forward_source_example()).expect("forward shader validates");
    check::<CameraRaw>(&module);
    check::<PointLightRaw>(&module);
    check::<SpotLightRaw>(&module);
    check::<DirectionalLightRaw>(&module);
    check::<LightsRaw>(&module);
    check::<RectLightRaw>(&module);
    check::<SphereLightRaw>(&module);
    check::<DiscLightRaw>(&module);
    check::<AreaLightsRaw>(&module);
    check::<MaterialRaw>(&module);
    check::<ObjectRaw>(&module);
    let (shadows, _) =
        shader::validate("shadows", &shader::forward_source_shadows()).expect("shadowed shader validates");
    check::<ShadowViewRaw>(&shadows);
    check::<ShadowViewsRaw>(&shadows);
    let clustered = shade::plan::FeatureSet {
        clustered: true,
        point_ranges: true,
        ..shade::plan::FeatureSet::of(&shade::Scene::default_scene())
    };
    let (clusters, _) = shader::validate("clustered", &shader::forward_source(&clustered, &Default::default()))
        .expect("clustered shader validates");
    check::<ClustersRaw>(&clusters);
    let (parity, _) = shader::validate("parity", &shader::parity_source()).expect("parity shader validates");
    check::<ParityInputRaw>(&parity);
    check::<ParityOutputRaw>(&parity);
    let (present, _) = shader::validate("present", &shader::present_source()).expect("present shader validates");
    check::<PresentRaw>(&present);
    let (assign, _) = shader::validate("assign", &shader::assign_source()).expect("assign shader validates");
    check::<AssignRaw>(&assign);
}

#[test]
fn lights_fit_a_uniform_binding() {
    // WebGPU's guaranteed minimum uniform binding size.
    assert!(std::mem::size_of::<LightsRaw>() <= 65536);
    assert!(std::mem::size_of::<ShadowViewsRaw>() <= 65536);
}
