// In AddressSanitizer builds (CMake -DFACET_SANITIZE=address,...), LeakSanitizer reports
// allocations that Mesa's libOSMesa makes in OSMesaMakeCurrent and keeps past
// OSMesaDestroyContext (measured with Mesa 22.3.6: 480 bytes in 5 objects for one
// context), and fails the peer's exit status. They are Mesa's, not facet's, so the peer
// suppresses leaks whose allocation stack is in libOSMesa; facet's own code is still
// checked. LeakSanitizer calls this hook at start-up; other builds do not define it.
#if defined(__SANITIZE_ADDRESS__)
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
#endif
