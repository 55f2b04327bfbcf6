// cmocka from C++: its header needs these C headers first, and it defines
// macros (fail, skip) that clash with the standard library: include this
// header after every other.
#pragma once

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

extern "C" {
#include <cmocka.h>
}
