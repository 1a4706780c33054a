// Placeholder (development skeleton).
#include "pursuit/view/frames.hpp"
