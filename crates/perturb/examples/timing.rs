fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(10);
    let r = twistcar_model::reduce(&twistcar_model::BodyFrameModel::twistcar()).unwrap();
    let t = std::time::Instant::now();
    let _ = twistcar_perturb::expand_angle(&r, twistcar_perturb::Configuration::Twistcar, n, &mut |k, _| {
        eprint!(" {k}:{:?}", t.elapsed())
    })
    .unwrap();
    eprintln!("\norder {n}: {:?}", t.elapsed());
}
