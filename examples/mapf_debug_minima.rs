use sbp::mapf::guide::Ties;
use sbp::mapf::{GuideKind, Guides, Instance};
use sbp::puzzle::movingai::{read_map_file, read_scen_file};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let map = read_map_file(a[1].as_ref()).unwrap();
    let scen = read_scen_file(a[2].as_ref()).unwrap();
    let agents = scen.agents(&map, 100).unwrap();
    let inst = Instance::new(&map, &agents);
    let g = Guides::with_ties(&inst, GuideKind::Field, Ties::Raw).unwrap();
    for delta in [1e-4, 1e-6, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14, 1e-15] {
        let mut minima = 0;
        let mut cells = 0;
        for i in 0..inst.agents() {
            for v in 0..inst.vertex_count() as u32 {
                if v == inst.goals[i] { continue; }
                cells += 1;
                let val = |u: u32| g.value(i, u) + delta * g.distance(i, u) as f64;
                if !inst.neighbors(v).iter().any(|&u| val(u) < val(v)) { minima += 1; }
            }
        }
        println!("delta {delta:e}: minima {minima} of {cells}");
    }
}
