#pragma once
// cpp-httplib for the service. httplib.h includes <resolv.h>, which defines the macro `_res`,
// a parameter name inside Eigen: Eigen must be parsed first in any file that sees both.

// clang-format off
#include <Eigen/Core>
#include <httplib.h>
// clang-format on
