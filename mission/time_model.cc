#include "mission/time_model.h"
