// fuzz_poly.cpp: libFuzzer target for meshgen's polygon reader and its exact validation
// (parse_polygon + validate_domain, CGAL predicates); an error is an mg::Error, anything
// else (a crash, another exception, a sanitizer report) is a bug.
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include "../meshgen/meshgen.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    std::istringstream in(std::string(reinterpret_cast<const char *>(data), size));
    try {
        mg::Domain d = mg::parse_polygon(in, "fuzz.poly");
        mg::validate_domain(d, "fuzz.poly");
        if (d.loops.empty()) std::abort();
        (void)mg::domain_area(d);
        (void)mg::domain_perimeter(d);
    } catch (const mg::Error &) {
    }
    return 0;
}
