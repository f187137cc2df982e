#pragma once
// cpp-httplib for the service. httplib.h includes <resolv.h>, which defines the macro `_res`,
// a parameter name inside Eigen: Eigen must be parsed first in any file that sees both.

#include <httplib.h>

#include <Eigen/Core>
