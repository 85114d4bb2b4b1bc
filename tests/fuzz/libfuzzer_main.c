/* libfuzzer_main.c -- the libFuzzer entry of one fuzz target, chosen at compile time with
 * -DFUZZ_ENTRY=fuzz_param_file (tests/fuzz/fuzz.mk builds one program per target). */
#include "tests/fuzz/fuzz_harness.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return FUZZ_ENTRY(data, size);
}
