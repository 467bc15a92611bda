+ PLATFORM:linux WireSculpt 0.1.0 .
PATH+:=bin
+ PLATFORM:win64 WireSculpt 0.1.0 .
PATH+:=bin
+ PLATFORM:mac WireSculpt 0.1.0 .
PATH+:=bin
