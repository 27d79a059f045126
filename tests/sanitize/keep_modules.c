/* Preloaded by scripts/sanitize.sh: dlclose() does nothing, so a library a GL driver loads and
 * unloads at exit (Mesa's DRI driver under GLX) keeps its name in LeakSanitizer's report. A
 * leak inside an unloaded module is reported as "<unknown module>", which no suppression can
 * name (tests/sanitize/lsan.supp names the driver's own leaks by module). */
int dlclose(void* handle) {
  (void)handle;
  return 0;
}
