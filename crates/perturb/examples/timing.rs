fn main() {
    let r = twistcar_model::reduce(&twistcar_model::BodyFrameModel::twistcar()).unwrap();
    for n in [4usize, 8, 10, 12] {
        let t = std::time::Instant::now();
        let _ =
            twistcar_perturb::expand_angle(&r, twistcar_perturb::Configuration::Twistcar, n, &mut |_, _| {}).unwrap();
        eprintln!("order {n}: {:?}", t.elapsed());
    }
}
