#include "apps/pattern_chart.h"
