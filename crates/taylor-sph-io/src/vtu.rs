//! VTK XML files of a body, for ParaView, meshio and pyvista: one
//! unstructured grid per snapshot (`.vtu`: the real particles as points, the
//! lattice's cells as lines in 1D, quadrilaterals in 2D, hexahedra in 3D,
//! every field as point data) and a collection (`.pvd`) that opens them as a
//! time series.

use std::fmt::Write as _;
use taylor_sph::dimension::{Dim, Dimension};
use taylor_sph::geometry::Cells;
use taylor_sph::{Sample, Snapshot};

/// VTK's cell type of a cell of D dimensions, and the order of its corners
/// (by the lattice's corner numbering, bit a: +1 along axis a): a line, a
/// quadrilateral counter-clockwise, a hexahedron bottom then top.
fn cell_type(d: usize) -> (u8, &'static [usize]) {
    match d {
        1 => (3, &[0, 1]),
        2 => (9, &[0, 1, 3, 2]),
        _ => (12, &[0, 1, 3, 2, 4, 5, 7, 6]),
    }
}

/// One data array of `values`, `components` per point, in ASCII with every
/// digit of each f64.
fn data_array(out: &mut String, name: &str, components: usize, values: impl Iterator<Item = f64>) {
    let _ = write!(
        out,
        "        <DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"{components}\" format=\"ascii\">\n         "
    );
    for v in values {
        let _ = write!(out, " {v:?}");
    }
    out.push_str("\n        </DataArray>\n");
}

/// The snapshot as a VTK unstructured grid on the lattice's `cells` (each by
/// its corners' real particles, in the lattice's order:
/// `taylor_sph::geometry::Lattice::cells`): the point data `velocity` (m/s,
/// three components, zero beyond D), the stress components (Pa) and the
/// strain components (tensor strain) by their names, `kappa`, `damage`,
/// `failed` (1 for a failed particle, whose damage is set to 1, else 0), and
/// the von Mises stress `mises` and the pressure `pressure` (Pa).
pub fn vtu<const D: usize>(snapshot: &Snapshot<D>, cells: &Cells) -> Vec<u8>
where
    Dim<D>: Dimension<D>,
{
    let samples = &snapshot.samples;
    let mut out = String::new();
    out.push_str("<?xml version=\"1.0\"?>\n");
    out.push_str(
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n",
    );
    let _ = writeln!(
        out,
        "  <UnstructuredGrid>\n    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\"> {:?} </DataArray>\n    </FieldData>",
        snapshot.time
    );
    let _ = writeln!(
        out,
        "    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">",
        samples.len(),
        cells.len()
    );
    point_data(&mut out, samples);
    out.push_str("      <Points>\n");
    data_array(
        &mut out,
        "position",
        3,
        samples.iter().flat_map(|s| padded(&s.position)),
    );
    out.push_str("      </Points>\n");
    cell_data::<D>(&mut out, cells);
    out.push_str("    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
    out.into_bytes()
}

/// A vector of D components with zeros to three, as VTK's vectors are.
fn padded<const D: usize>(v: &[f64; D]) -> [f64; 3] {
    std::array::from_fn(|a| if a < D { v[a] } else { 0.0 })
}

/// The `PointData` of the samples: the fields of [`vtu`].
fn point_data<const D: usize>(out: &mut String, samples: &[Sample<D>])
where
    Dim<D>: Dimension<D>,
{
    out.push_str("      <PointData Vectors=\"velocity\">\n");
    let velocity = samples.iter().flat_map(|s| padded(&s.velocity));
    data_array(out, "velocity", 3, velocity);
    for (c, name) in Dim::<D>::STRESS.iter().enumerate() {
        data_array(out, name, 1, samples.iter().map(|s| s.stress.as_ref()[c]));
    }
    for (c, name) in Dim::<D>::STRAIN.iter().enumerate() {
        data_array(out, name, 1, samples.iter().map(|s| s.strain.as_ref()[c]));
    }
    data_array(out, "kappa", 1, samples.iter().map(|s| s.kappa));
    data_array(out, "damage", 1, samples.iter().map(|s| s.damage));
    // A failed particle, and only it, has D = 1.
    let failed = samples.iter().map(|s| f64::from(u8::from(s.damage == 1.0)));
    data_array(out, "failed", 1, failed);
    let mises = samples.iter().map(|s| Dim::<D>::von_mises(&s.stress));
    data_array(out, "mises", 1, mises);
    let pressure = samples.iter().map(|s| Dim::<D>::pressure(&s.stress));
    data_array(out, "pressure", 1, pressure);
    out.push_str("      </PointData>\n");
}

/// The `Cells`: lines, quads or hexahedra of the lattice's cells
/// ([`cell_type`]).
fn cell_data<const D: usize>(out: &mut String, cells: &Cells) {
    let ints =
        |out: &mut String, name: &str, kind: &str, values: &mut dyn Iterator<Item = usize>| {
            let _ = write!(
                out,
                "        <DataArray type=\"{kind}\" Name=\"{name}\" format=\"ascii\">\n         "
            );
            for v in values {
                let _ = write!(out, " {v}");
            }
            out.push_str("\n        </DataArray>\n");
        };
    let (kind, order) = cell_type(D);
    out.push_str("      <Cells>\n");
    let connectivity = &mut cells.iter().flat_map(|c| order.iter().map(move |&k| c[k]));
    ints(out, "connectivity", "Int64", connectivity);
    let offsets = &mut (1..=cells.len()).map(|k| order.len() * k);
    ints(out, "offsets", "Int64", offsets);
    ints(
        out,
        "types",
        "UInt8",
        &mut cells.iter().map(|_| usize::from(kind)),
    );
    out.push_str("      </Cells>\n");
}

/// The collection of `files` (time, path relative to the `.pvd`).
pub fn pvd(files: &[(f64, String)]) -> Vec<u8> {
    let mut out = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, file) in files {
        let _ = writeln!(
            out,
            "    <DataSet timestep=\"{t:?}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        );
    }
    out.push_str("  </Collection>\n</VTKFile>\n");
    out.into_bytes()
}
