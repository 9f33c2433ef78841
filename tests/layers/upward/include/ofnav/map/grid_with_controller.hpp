// Fixture for the layering check: map (layer 1) including control (layer 4) must be refused.
#pragma once
#include "ofnav/control/controller.hpp"
