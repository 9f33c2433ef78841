// Fixture for the layering check: a module folder with no layer must be refused.
#include "ofnav/map/occupancy_grid.hpp"
