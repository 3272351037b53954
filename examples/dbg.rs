use meshpatch::segment::*;
use meshpatch::mesh::io::read_mesh;
use meshpatch::symmetry::read_symmetry_for;
fn main() {
    let mesh = read_mesh(std::path::Path::new("../shared/data/tosca/cat0.off")).unwrap().mesh;
    let map = read_symmetry_for("../shared/data/tosca/cat0.sym.txt", false, &mesh).unwrap();
    let o = SegmentOptions { n_patches: 100, overlap: 0.2, ..Default::default() };
    let t = std::time::Instant::now();
    let s = segment(&mesh, map.as_slice(), &o, &|_| {}).unwrap();
    println!("total {:?}", t.elapsed());
    println!("{}", s.timings.to_json());
    let r = report(&s);
    println!("{:?}", r.fronts);
    println!("SU {} {}", r.su_core_percent, r.su_grown_percent);
}
