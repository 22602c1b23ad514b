// libsystemc.so's own main() calls sc_main(), so the library references it even though our programs bring
// their own main() and drive the kernel with sc_start(). This definition satisfies the reference; it is
// compiled into every executable that links adas_vp (an INTERFACE source of adas_systemc).
#include <cstdio>

// Default visibility: an in-process VP library (hidden by default) must still offer it to libsystemc.so.
extern "C" __attribute__((visibility("default"))) int sc_main(int, char*[])
{
    std::fprintf(stderr, "sc_main called: this program drives SystemC from its own main()\n");
    return 1;
}
