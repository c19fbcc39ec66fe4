#include "bioforage/metrics.h"
