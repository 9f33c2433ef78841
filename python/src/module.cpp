// ofnav._core: the C++ core as a Python extension module. The pure-Python package `ofnav`
// (python/ofnav/) wraps it with defaults, type hints and the Gymnasium-style environment.
#include "bindings.hpp"
#include "ofnav/planning/planner_factory.hpp"
#ifdef OFNAV_HAVE_OMPL
#include "ofnav/ompl/rrt_star.hpp"
#endif

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  m.doc() = "ofnav's C++ core: maps, planners, controllers, scenarios and the evaluation harness";
#ifdef OFNAV_HAVE_OMPL
  ofnav::ompl::registerPlanners();  // rrt-star, as the CLI's main does
  m.attr("HAVE_OMPL") = true;
#else
  m.attr("HAVE_OMPL") = false;
#endif
  ofnav::python::bindErrors(m);
  ofnav::python::bindMaps(m);
  ofnav::python::bindPlanning(m);
  ofnav::python::bindControl(m);
  ofnav::python::bindScenarios(m);
  ofnav::python::bindSession(m);
}
