// Maps: occupancy grids (from files, NumPy and the generators), distance fields and the
// planning map. Arrays are (height, width), indexed [row, col], row 0 at the bottom (the
// grid's own layout, nav_msgs/OccupancyGrid's): np.flipud gives image order.
#include <filesystem>

#include "bindings.hpp"
#include "ofnav/io/map_loader.hpp"
#include "ofnav/map/distance_field.hpp"
#include "ofnav/map/map_generators.hpp"
#include "ofnav/planning/planning_map.hpp"
#include "params.hpp"

namespace ofnav::python {

namespace {

namespace fs = std::filesystem;

/// A read-only (rows, cols) view of `data`, keeping `owner` alive.
template <class T>
py::array readOnlyView(const T* data, int rows, int cols, py::handle owner) {
  py::array a(py::dtype::of<T>(), {rows, cols},
              {static_cast<py::ssize_t>(sizeof(T)) * cols, static_cast<py::ssize_t>(sizeof(T))},
              data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

OccupancyGrid gridFromNumpy(const py::array& array, double resolution, const py::handle& origin) {
  if (array.ndim() != 2) {
    throw std::invalid_argument("OccupancyGrid.from_numpy: expected a 2-D (height, width) array, "
                                "got " + std::to_string(array.ndim()) + " dimensions");
  }
  const char kind = array.dtype().kind();
  if (kind != 'b' && kind != 'i' && kind != 'u') {
    throw std::invalid_argument(
        "OccupancyGrid.from_numpy: expected a bool or integer array (0 free, 1 occupied, 2 "
        "unknown), got dtype " + std::string(py::str(array.dtype())));
  }
  const auto rows = array.shape(0), cols = array.shape(1);
  if (rows <= 0 || cols <= 0) {
    throw std::invalid_argument("OccupancyGrid.from_numpy: expected a non-empty array, got shape (" +
                                std::to_string(rows) + ", " + std::to_string(cols) + ")");
  }
  const Pose2 o = origin.is_none() ? Pose2{} : toPose(origin, "origin");
  OccupancyGrid grid(static_cast<int>(cols), static_cast<int>(rows), resolution, o);
  const auto values = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(array);
  const auto v = values.unchecked<2>();
  for (py::ssize_t r = 0; r < rows; ++r) {
    for (py::ssize_t c = 0; c < cols; ++c) {
      const long long x = v(r, c);
      if (x < 0 || x > 2) {
        throw std::invalid_argument("OccupancyGrid.from_numpy: element [" + std::to_string(r) +
                                    ", " + std::to_string(c) + "] is " + std::to_string(x) +
                                    "; cells are 0 (free), 1 (occupied) or 2 (unknown)");
      }
      grid.set(Cell{static_cast<int>(c), static_cast<int>(r)}, static_cast<CellState>(x));
    }
  }
  return grid;
}

}  // namespace

void bindMaps(py::module_& m) {
  py::enum_<CellState>(m, "CellState", "A cell's state; its value is the NumPy code.")
      .value("FREE", CellState::Free)
      .value("OCCUPIED", CellState::Occupied)
      .value("UNKNOWN", CellState::Unknown);
  py::enum_<UnknownCells>(m, "UnknownCells", "How unknown cells count for planning.")
      .value("OCCUPIED", UnknownCells::Occupied)
      .value("FREE", UnknownCells::Free);

  py::class_<Pose2>(m, "Pose2", "A planar pose: x, y [m] and yaw [rad], counter-clockwise from +x.")
      .def(py::init<>())
      .def(py::init([](double x, double y, double yaw) { return Pose2{x, y, yaw}; }),
           py::arg("x"), py::arg("y"), py::arg("yaw") = 0.0)
      .def_readwrite("x", &Pose2::x)
      .def_readwrite("y", &Pose2::y)
      .def_readwrite("yaw", &Pose2::yaw)
      .def("__iter__", [](const Pose2& p) { return py::iter(py::make_tuple(p.x, p.y, p.yaw)); })
      .def("__eq__", [](const Pose2& a, const Pose2& b) { return a == b; })
      .def("__repr__", [](const Pose2& p) {
        return "Pose2(x=" + std::string(py::str(py::float_(p.x))) + ", y=" +
               std::string(py::str(py::float_(p.y))) + ", yaw=" +
               std::string(py::str(py::float_(p.yaw))) + ")";
      });

  py::class_<OccupancyGrid>(m, "OccupancyGrid",
                            "An occupancy grid in the ROS convention: cell (col, row) with row 0 "
                            "at the bottom; the origin is the pose of cell (0, 0)'s lower-left "
                            "corner.")
      .def(py::init([](int width, int height, double resolution, py::object origin,
                       CellState fill) {
             return OccupancyGrid(width, height, resolution,
                                  origin.is_none() ? Pose2{} : toPose(origin, "origin"), fill);
           }),
           py::arg("width"), py::arg("height"), py::arg("resolution"),
           py::arg("origin") = py::none(), py::arg("fill") = CellState::Free)
      .def_static("from_numpy", &gridFromNumpy, py::arg("array"), py::arg("resolution"),
                  py::arg("origin") = py::none(),
                  "A grid from a (height, width) array indexed [row, col], row 0 at the bottom: "
                  "0 free, 1 occupied, 2 unknown (a bool array: True is occupied).")
      .def_property_readonly("width", &OccupancyGrid::width)
      .def_property_readonly("height", &OccupancyGrid::height)
      .def_property_readonly("resolution", &OccupancyGrid::resolution)
      .def_property_readonly("origin", [](const OccupancyGrid& g) { return g.origin(); })
      .def(
          "to_numpy",
          [](py::object self) {
            const auto& g = py::cast<const OccupancyGrid&>(self);
            static_assert(sizeof(CellState) == 1);
            return readOnlyView(reinterpret_cast<const std::uint8_t*>(g.cells().data()),
                                g.height(), g.width(), self);
          },
          "A zero-copy read-only uint8 view (height, width) of the cells: 0 free, 1 occupied, 2 "
          "unknown. It keeps the grid alive.")
      .def("counts",
           [](const OccupancyGrid& g) {
             const CellCounts c = g.counts();
             py::dict d;
             d["free"] = c.free;
             d["occupied"] = c.occupied;
             d["unknown"] = c.unknown;
             return d;
           })
      .def(
          "world_to_cell",
          [](const OccupancyGrid& g, double x, double y) -> py::object {
            const auto c = g.worldToCell(Vec2(x, y));
            if (!c) return py::none();
            return py::make_tuple(c->col, c->row);
          },
          py::arg("x"), py::arg("y"), "(col, row) of the cell holding the point, None outside.")
      .def(
          "cell_center",
          [](const OccupancyGrid& g, int col, int row) {
            const Vec2 p = g.cellCenter(Cell{col, row});
            return py::make_tuple(p.x(), p.y());
          },
          py::arg("col"), py::arg("row"))
      .def("__repr__", [](const OccupancyGrid& g) {
        return "OccupancyGrid(width=" + std::to_string(g.width()) +
               ", height=" + std::to_string(g.height()) +
               ", resolution=" + std::string(py::str(py::float_(g.resolution()))) + ")";
      });

  m.def(
      "load_map",
      [](const py::object& path) {
        const fs::path file = py::cast<std::string>(py::str(
            py::module_::import("os").attr("fspath")(path)));
        py::gil_scoped_release release;
        return io::loadMap(file);
      },
      py::arg("path"),
      "Reads a ROS map_server .yaml (with its .pgm or .png) or a Moving AI .map file.");

  m.def(
      "generate_map",
      [](const std::string& kind, py::kwargs options) {
        MapGeneratorOptions o;
        o.kind = mapKindFromString(kind);
        readParams(options, o, "generate_map");
        o.validate();
        py::gil_scoped_release release;
        return generateMap(o);
      },
      py::arg("kind"),
      "A seeded map from a generator (random, rooms, maze, corridors, barn); the keyword "
      "arguments are a scenario's map.generator keys (generator_parameters()).");
  m.def(
      "generator_parameters", [] { return writeParams(MapGeneratorOptions{}); },
      "The generators' keys and their defaults.");

  py::class_<PlanningMap, std::shared_ptr<PlanningMap>>(
      m, "PlanningMap",
      "A grid with its distance field and the traversable cells of the inflated robot.")
      .def(py::init([](const OccupancyGrid& grid, double inflation_radius_m, UnknownCells unknown,
                       bool border_is_obstacle) {
             PlanningMapOptions o;
             o.inflation_radius_m = inflation_radius_m;
             o.unknown = unknown;
             o.border_is_obstacle = border_is_obstacle;
             o.validate();
             py::gil_scoped_release release;
             return std::make_shared<PlanningMap>(grid, o);
           }),
           py::arg("grid"), py::arg("inflation_radius_m") = PlanningMapOptions{}.inflation_radius_m,
           py::arg("unknown") = PlanningMapOptions{}.unknown,
           py::arg("border_is_obstacle") = PlanningMapOptions{}.border_is_obstacle)
      .def_property_readonly("grid", &PlanningMap::grid, py::return_value_policy::reference_internal)
      .def_property_readonly("inflation_radius_m",
                             [](const PlanningMap& p) { return p.options().inflation_radius_m; })
      .def(
          "distance_field",
          [](py::object self) {
            const auto& p = py::cast<const PlanningMap&>(self);
            const DistanceField& f = p.distanceField();
            return readOnlyView(f.distances().data(), f.height(), f.width(), self);
          },
          "A zero-copy read-only float64 view (height, width): each cell centre's distance [m] "
          "to the nearest blocked cell centre (inf when nothing is blocked).")
      .def(
          "traversable",
          [](py::object self) {
            const auto& p = py::cast<const PlanningMap&>(self);
            return readOnlyView(p.traversableMask().data(), p.grid().height(), p.grid().width(),
                                self);
          },
          "A zero-copy read-only uint8 view (height, width): 1 where the inflated robot fits.")
      .def(
          "obstacle_distance",
          [](const PlanningMap& p, double x, double y) {
            return p.distanceField().obstacleDistance(Vec2(x, y));
          },
          py::arg("x"), py::arg("y"),
          "Exact distance [m] from a world point to the nearest blocked cell (0 inside one).")
      .def("__repr__", [](const PlanningMap& p) {
        return "PlanningMap(" + std::to_string(p.grid().width()) + "x" +
               std::to_string(p.grid().height()) + " cells, inflation_radius_m=" +
               std::string(py::str(py::float_(p.options().inflation_radius_m))) + ")";
      });
}

}  // namespace ofnav::python
