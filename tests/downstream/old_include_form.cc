// Must NOT compile against an installed blockwork: the package puts only
// <prefix>/include on the include path, so a header is reachable only as
// <blockwork/framework/system.h>, never as <framework/system.h> (which would
// collide with any other library that has a framework/ folder).
#include <framework/system.h>

int main() { return 0; }
