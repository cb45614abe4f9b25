//! Writing a [`Mesh`] as Wavefront OBJ text (the caller writes the file).

use std::fmt::Write;

use super::Mesh;

/// The OBJ text of `mesh`: `comment` as `#` lines, one `v x y z [r g b]` per vertex (positions
/// with 6 decimals, colours with 3), `g NAME` wherever the face group changes (when there are
/// several groups; else one `o NAME` before the vertices), and one 1-based `f a b c` per triangle.
pub fn obj_string(mesh: &Mesh, comment: &str) -> String {
    let mut s = String::new();
    for line in comment.lines() {
        let _ = writeln!(s, "# {line}");
    }
    let several = mesh.groups.len() > 1;
    if !several && let Some(name) = mesh.groups.first() {
        let _ = writeln!(s, "o {name}");
    }
    let clean = |x: f64| if x == 0.0 { 0.0 } else { x }; // never "-0.000000"
    for (i, p) in mesh.positions.iter().enumerate() {
        let _ = write!(s, "v {:.6} {:.6} {:.6}", clean(p.x), clean(p.y), clean(p.z));
        if let Some(c) = mesh.vertex_colour.as_ref().and_then(|c| c.get(i)) {
            let _ = write!(s, " {:.3} {:.3} {:.3}", c[0], c[1], c[2]);
        }
        s.push('\n');
    }
    let mut current = None;
    for (t, tri) in mesh.triangles.iter().enumerate() {
        if several {
            let g = mesh.face_group.get(t).copied();
            if g != current {
                current = g;
                if let Some(name) = g.and_then(|g| mesh.groups.get(g as usize)) {
                    let _ = writeln!(s, "g {name}");
                }
            }
        }
        let _ = writeln!(s, "f {} {} {}", tri[0] + 1, tri[1] + 1, tri[2] + 1);
    }
    s
}
