# A reader of legacy VTK ASCII polydata (VTK file formats, "Simple Legacy Formats"), as
# ParaView's legacy reader takes it: the four header lines, DATASET POLYDATA, POINTS n type and
# 3n numbers, LINES / POLYGONS / VERTICES n size with size integers, each cell's count then its
# point indices (each < n), POINT_DATA n with SCALARS (name type 1, LOOKUP_TABLE, n values) and
# VECTORS (name type, 3n finite numbers). Prints "points N cells C vectors V" or an error
# naming the line; exit 1 on an error.
# usage: awk -f vtk_check.awk FILE
function fail(msg) { printf "%s:%d: %s\n", FILENAME, FNR, msg; bad = 1; exit 1 }
function num(t) { return t ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
function int_ok(t) { return t ~ /^[0-9]+$/ }
FNR == 1 { if ($0 !~ /^# vtk DataFile Version [0-9]\.[0-9]$/) fail("expected '# vtk DataFile Version x.y'"); next }
FNR == 2 { if (length($0) > 255) fail("title longer than 255 characters"); next }
FNR == 3 { if ($0 != "ASCII") fail("expected ASCII"); next }
FNR == 4 { if ($0 != "DATASET POLYDATA") fail("expected DATASET POLYDATA"); next }
{
  for (i = 1; i <= NF; i++) {
    t = $i
    if (want > 0) { # numbers of the section being read
      if (kind == "real" && !num(t)) fail("expected a number, found '" t "'")
      if (kind == "cell") {
        if (!int_ok(t)) fail("expected an integer, found '" t "'")
        if (left == 0) { left = t + 0; ncellpts += left } # a cell's point count
        else { if (t + 0 >= npoints) fail("point index " t " beyond " npoints " points"); left-- }
      }
      want--
      if (want == 0 && kind == "cell" && left != 0) fail("a cell cut short")
      continue
    }
    if (t == "POINTS") { npoints = $(i + 1) + 0; if (!int_ok($(i + 1)) || $(i + 2) !~ /^(float|double)$/) fail("POINTS n float|double"); want = 3 * npoints; kind = "real"; i += 2; continue }
    if (t == "LINES" || t == "POLYGONS" || t == "VERTICES" || t == "TRIANGLE_STRIPS") {
      if (!npoints) fail(t " before POINTS")
      if (!int_ok($(i + 1)) || !int_ok($(i + 2))) fail(t " n size")
      ncells += $(i + 1); want = $(i + 2) + 0; kind = "cell"; left = 0; i += 2; continue
    }
    if (t == "POINT_DATA") { if ($(i + 1) + 0 != npoints) fail("POINT_DATA " $(i + 1) " for " npoints " points"); i += 1; continue }
    if (t == "SCALARS") { if ($(i + 3) != "1") fail("SCALARS name type 1"); scal = 1; i += 3; continue }
    if (t == "LOOKUP_TABLE") { if (!scal) fail("LOOKUP_TABLE outside SCALARS"); want = npoints; kind = "real"; scal = 0; i += 1; continue }
    if (t == "VECTORS") { if ($(i + 2) !~ /^(float|double)$/) fail("VECTORS name float|double"); nvec++; want = 3 * npoints; kind = "real"; i += 2; continue }
    fail("unexpected '" t "'")
  }
}
END {
  if (bad) exit 1
  if (want > 0) { printf "%s: the file ends %d values short\n", FILENAME, want; exit 1 }
  printf "points %d cells %d vectors %d\n", npoints, ncells, nvec
}
