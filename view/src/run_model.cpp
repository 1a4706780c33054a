// Placeholder (development skeleton).
#include "pursuit/view/run_model.hpp"
