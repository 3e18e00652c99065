// cgal_bench.cpp -- the reference point of issue 12: CGAL 5.5's mean-value
// coordinates parameterization onto the square (Floater 2003 weights, the
// border by arc length with default corners), on the same OBJ the CLI reads.
// Not part of the product: built by `make bench` only when CGAL is
// installed, and it writes nothing.
//
//   cgal_bench MESH.obj
//
// Prints one line: "cgal nv=.. nf=.. read_ms=.. param_ms=.. total_ms=..
// status=..", where param_ms covers the border, the weights and CGAL's
// default solver (Eigen's BiCGSTAB with an incomplete LUT preconditioner),
// and status is CGAL's error code (0 = success).
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Square_border_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <chrono>
#include <cstdio>

typedef CGAL::Simple_cartesian<double> Kernel;
typedef Kernel::Point_2 Point_2;
typedef Kernel::Point_3 Point_3;
typedef CGAL::Surface_mesh<Point_3> Mesh;
typedef boost::graph_traits<Mesh>::halfedge_descriptor halfedge_descriptor;
typedef boost::graph_traits<Mesh>::vertex_descriptor vertex_descriptor;

namespace SMP = CGAL::Surface_mesh_parameterization;

static double ms_since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
        .count();
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: cgal_bench MESH.obj\n");
        return 2;
    }
    auto t0 = std::chrono::steady_clock::now();
    Mesh mesh;
    if (!CGAL::IO::read_polygon_mesh(argv[1], mesh) || mesh.is_empty()) {
        std::fprintf(stderr, "cgal_bench: cannot read %s\n", argv[1]);
        return 1;
    }
    double read_ms = ms_since(t0);

    auto t1 = std::chrono::steady_clock::now();
    // The longest border cycle is the patch's boundary.
    halfedge_descriptor border = CGAL::Polygon_mesh_processing::longest_border(mesh).first;
    auto uv = mesh.add_property_map<vertex_descriptor, Point_2>("v:uv").first;
    typedef SMP::Square_border_arc_length_parameterizer_3<Mesh> Border;
    typedef SMP::Mean_value_coordinates_parameterizer_3<Mesh, Border> Parameterizer;
    SMP::Error_code status = SMP::parameterize(mesh, Parameterizer(), border, uv);
    double param_ms = ms_since(t1);

    std::printf("cgal nv=%zu nf=%zu read_ms=%.1f param_ms=%.1f total_ms=%.1f status=%d\n",
                static_cast<size_t>(mesh.number_of_vertices()),
                static_cast<size_t>(mesh.number_of_faces()), read_ms, param_ms, ms_since(t0),
                static_cast<int>(status));
    return status == SMP::OK ? 0 : 1;
}
