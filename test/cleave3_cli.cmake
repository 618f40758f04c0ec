# Command-line behaviour of cleave3: exit codes and error messages.
# Run by CTest: cmake -DCLEAVE3=... -DDATA_DIR=... -DWORK_DIR=... -P cleave3_cli.cmake
file(MAKE_DIRECTORY ${WORK_DIR})
set(failures 0)

# expect(<exit code> <regex matched against stdout+stderr> args...)
function(expect code regex)
  execute_process(COMMAND ${CLEAVE3} ${ARGN}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  set(all "${out}${err}")
  if(NOT rc STREQUAL "${code}" OR NOT all MATCHES "${regex}")
    message(SEND_ERROR "cleave3 ${ARGN}: exit ${rc} (expected ${code}), output must match '${regex}':\n${all}")
  else()
    message(STATUS "ok: cleave3 ${ARGN} -> ${rc}")
  endif()
endfunction()

set(good ${DATA_DIR}/kuhn_box_two_materials.mesh)
file(WRITE ${WORK_DIR}/garbage.mesh "MeshVersionFormatted 1\nDimension 3\nVertices\n2\n0 0 0 0\n1 oops 0 0\nEnd\n")
# One vertex moved through the opposite face of its tetrahedra: inverted tets.
file(READ ${good} text)
string(REPLACE "\n0 0 0 0\n" "\n0.9 0.9 0.9 0\n" broken "${text}")
file(WRITE ${WORK_DIR}/inverted.mesh "${broken}")

expect(0 "Usage:" --help)
expect(0 "cleave3 \\(Lattice Cleaving 3\\) [0-9]+\\.[0-9]+\\.[0-9]+" --version)
expect(2 "no arguments")
expect(0 "Validity: VALID" --check ${good})
expect(0 "\"valid\": true" --check ${good} --json)
expect(1 "Validity: INVALID" --check ${WORK_DIR}/inverted.mesh)
expect(2 "cannot open '.*missing.mesh'" --check ${WORK_DIR}/missing.mesh)
expect(2 "cannot read '.*garbage.mesh': medit, line 6: expected a vertex coordinate, found 'oops'"
       --check ${WORK_DIR}/garbage.mesh)
expect(2 "option --check needs a value" --check)
expect(2 "unknown option '--frobnicate'" --check ${good} --frobnicate)
expect(2 "--check takes one mesh file" --check ${good} -o x.mesh)
# Check mode takes --threads (issue #14); the report does not depend on it.
expect(1 "Validity: INVALID" --check ${WORK_DIR}/inverted.mesh --threads 3)
foreach(n 1 2 8)
  execute_process(COMMAND ${CLEAVE3} --check ${WORK_DIR}/inverted.mesh --json --threads ${n}
    OUTPUT_VARIABLE report_${n} RESULT_VARIABLE rc_${n})
endforeach()
if(NOT rc_1 STREQUAL "1" OR NOT report_1 MATCHES "is inverted" OR NOT report_1 STREQUAL report_2
   OR NOT report_1 STREQUAL report_8)
  message(SEND_ERROR "cleave3 --check --json --threads 1/2/8: reports differ or are wrong (${rc_1}):\n${report_1}")
else()
  message(STATUS "ok: cleave3 --check --json: same report for --threads 1, 2 and 8")
endif()
expect(2 "--info takes input files only" --info ${good} --threads 2)
expect(2 "no output file" ${good})
expect(2 "option -o needs a value" ${good} -o)
expect(2 "option --cell-size: 'abc' is not a number" ${good} -o ${WORK_DIR}/x.mesh --cell-size abc)
expect(2 "option --cell-size: -1 must be positive" ${good} -o ${WORK_DIR}/x.mesh --cell-size -1)
expect(2 "option --cell-size: 0 must be positive" ${good} -o ${WORK_DIR}/x.mesh --cell-size 0)
expect(2 "option --alpha-short: 0.7 is not in \\(0, 0.5\\)" ${good} -o ${WORK_DIR}/x.mesh --alpha-short 0.7)
expect(2 "option --alpha-long: '1,5' is not a number" ${good} -o ${WORK_DIR}/x.mesh --alpha-long 1,5)
expect(2 "option --report needs a value" ${good} -o ${WORK_DIR}/x.mesh --report)
expect(2 "more than one input file" a.nrrd b.nrrd -o ${WORK_DIR}/x.mesh)
expect(2 "cannot open input '.*nothere.nrrd'" ${WORK_DIR}/nothere.nrrd -o ${WORK_DIR}/x.mesh)
expect(2 "--json only goes with --check" ${good} -o ${WORK_DIR}/x.mesh --json)

# Comfort options (issue #5).
set(mickey ${DATA_DIR}/cleaver_mickey.nrrd)
expect(0 "Examples:.*cleave3 -I c1.nii.gz" --help)
expect(0 "--strip LABELS.*--threads N.*--histogram FILE.*--plot FILE.*--quiet" --help)
expect(0 "dims: 63 x 63 x 63 \\(250047 voxels\\).*spacing: 1 1 1.*voxel type: uint8.*labels: 5 \\(label: voxels\\).*1: 232028.*5: 27"
       --info ${mickey})
expect(2 "--info needs an input file" --info)
expect(2 "--info takes input files only" --info ${mickey} -o ${WORK_DIR}/x.mesh)
expect(2 "option --threads: '0' is not a number of threads" ${mickey} -o ${WORK_DIR}/x.mesh --threads 0)
expect(2 "option --threads: 'two' is not a number of threads" ${mickey} -o ${WORK_DIR}/x.mesh --threads two)
expect(2 "option --strip: '1,,2' is not a comma-separated list" ${mickey} -o ${WORK_DIR}/x.mesh --strip 1,,2)
expect(2 "option -I needs one file per material" -I -o ${WORK_DIR}/x.mesh)

# Output encodings (issue #13): --ascii, --vtu-compression, .meshb and .vtm.
expect(0 "--ascii.*--vtu-compression C" --help)
expect(2 "option --vtu-compression: 'lz4' is not none, zlib or zlib-fast" ${mickey} -o ${WORK_DIR}/x.vtu --vtu-compression lz4)
expect(2 "option --vtu-compression needs a value" ${mickey} -o ${WORK_DIR}/x.vtu --vtu-compression)
expect(2 "output file '.*y_tetrahedra.vtu' given twice" ${mickey} -o ${WORK_DIR}/y.vtm -o ${WORK_DIR}/y_tetrahedra.vtu)
expect(0 "wrote .*enc_tetrahedra.vtu.*wrote .*enc_interfaces.vtu.*wrote .*enc.vtm.*wrote .*enc.meshb"
       ${mickey} -o ${WORK_DIR}/enc.vtm -o ${WORK_DIR}/enc.meshb --cell-size 4)
expect(0 "Validity: VALID" --check ${WORK_DIR}/enc.meshb)
file(READ ${WORK_DIR}/enc.meshb meshb_head LIMIT 8 HEX)
if(NOT meshb_head STREQUAL "0100000003000000")
  message(SEND_ERROR ".meshb must start with the int32 words 1 and 3 (version 3), not ${meshb_head}")
endif()
file(READ ${WORK_DIR}/enc_tetrahedra.vtu vtu_head LIMIT 1200)
if(NOT vtu_head MATCHES "<AppendedData encoding=\"raw\">" OR vtu_head MATCHES "compressor=")
  message(SEND_ERROR "the default .vtu must be raw (uncompressed) binary:\n${vtu_head}")
endif()
expect(0 "wrote .*z.vtu" ${mickey} -o ${WORK_DIR}/z.vtu --vtu-compression zlib --cell-size 4)
file(READ ${WORK_DIR}/z.vtu vtu_head LIMIT 400)
if(NOT vtu_head MATCHES "compressor=\"vtkZLibDataCompressor\"")
  message(SEND_ERROR "--vtu-compression zlib must write vtkZLibDataCompressor data:\n${vtu_head}")
endif()
expect(2 "give either a label volume INPUT or indicator volumes with -I" ${mickey} -I a.nrrd b.nrrd -o ${WORK_DIR}/x.mesh)
expect(2 "output file '.*x.node' given twice" ${mickey} -o ${WORK_DIR}/x.node -o ${WORK_DIR}/x.ele)
expect(2 "--open-boundary only goes with --check" ${mickey} -o ${WORK_DIR}/x.mesh --open-boundary)

# --quiet: nothing on stdout, nothing but warnings on stderr (label 5, a
# 3x3x3-voxel cube, may be off by more than 10% at cell size 3); --threads and --strip work; the
# stripped mesh passes --check --open-boundary (and fails plain --check: its
# boundary is off the box).
file(REMOVE ${WORK_DIR}/strip.mesh ${WORK_DIR}/strip.csv)
execute_process(COMMAND ${CLEAVE3} ${mickey} -o ${WORK_DIR}/strip.mesh --cell-size 3 --threads 2 --strip 1
                        --histogram ${WORK_DIR}/strip.csv --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out STREQUAL "" OR NOT err MATCHES "^(cleave3: warning: label [0-9]+[^\n]*\n)*$")
  message(SEND_ERROR "cleave3 --quiet: exit ${rc}, stdout '${out}', stderr '${err}' (expected 0, only warnings)")
else()
  message(STATUS "ok: --quiet --threads 2 --strip 1")
endif()
file(STRINGS ${WORK_DIR}/strip.csv csv)
list(LENGTH csv csv_lines)
list(GET csv 0 csv_header)
if(NOT csv_lines EQUAL 181 OR NOT csv_header STREQUAL "bin_start_degrees,bin_end_degrees,count")
  message(SEND_ERROR "--histogram: ${csv_lines} lines (expected 181), header '${csv_header}'")
endif()
file(READ ${WORK_DIR}/strip.mesh stripped)
if(stripped MATCHES "\n[0-9]+ [0-9]+ [0-9]+ [0-9]+ 1\n")
  message(SEND_ERROR "--strip 1: the mesh still has tetrahedra of material 1")
endif()
expect(0 "Validity: VALID" --check ${WORK_DIR}/strip.mesh --open-boundary)
expect(1 "Validity: INVALID" --check ${WORK_DIR}/strip.mesh)

# Grading (issues #4, #9): adaptive by default, --uniform turns it off; the graded
# mesh of the same finest cells is much smaller; the grading flags are
# validated.
expect(0 "adaptive \\(octree levels: [1-9]\\).*valid: yes" ${mickey} -o ${WORK_DIR}/graded.mesh --cell-size 2)
expect(0 ", uniform\n.*valid: yes" ${mickey} -o ${WORK_DIR}/uniform.mesh --cell-size 2 --uniform)
expect(0 "adaptive \\(octree levels: 1\\)" ${mickey} -o ${WORK_DIR}/capped.mesh --cell-size 2 --max-cell-size 4)
expect(2 "option --grading-rate: -1 must be positive" ${mickey} -o ${WORK_DIR}/x.mesh --grading-rate -1)
expect(2 "option --max-cell-size: 0 must be positive" ${mickey} -o ${WORK_DIR}/x.mesh --max-cell-size 0)
expect(2 "nowhere.nrrd" ${mickey} -o ${WORK_DIR}/x.mesh --sizing-field ${WORK_DIR}/nowhere.nrrd)
# Label indicators (issue 10): faithful by default, the B-splines on request
# (recorded in the report); a bad name or -I with the flag is a usage error.
expect(0 "valid: yes" ${mickey} -o ${WORK_DIR}/bspline2.mesh --cell-size 2 --label-indicators bspline2
       --report ${WORK_DIR}/bspline2.json)
file(READ ${WORK_DIR}/bspline2.json bspline2_report)
if(NOT bspline2_report MATCHES "\"label_indicators\": \"bspline2\"")
  message(SEND_ERROR "report of --label-indicators bspline2 does not say so")
endif()
expect(0 "valid: yes" ${mickey} -o ${WORK_DIR}/faithful.mesh --cell-size 2 --label-indicators faithful)
file(SHA256 ${WORK_DIR}/graded.mesh default_hash)
file(SHA256 ${WORK_DIR}/faithful.mesh faithful_hash)
file(SHA256 ${WORK_DIR}/bspline2.mesh bspline2_hash)
if(NOT default_hash STREQUAL faithful_hash OR default_hash STREQUAL bspline2_hash)
  message(SEND_ERROR "the default mesh must be the faithful one and differ from bspline2")
endif()
expect(2 "option --label-indicators: unknown indicators 'gauss' \\(expected faithful, bspline1, bspline2 or bspline3\\)"
       ${mickey} -o ${WORK_DIR}/x.mesh --label-indicators gauss)
expect(2 "--label-indicators applies to label volumes" -I ${mickey} ${mickey} -o ${WORK_DIR}/x.mesh
       --label-indicators bspline1)
file(SIZE ${WORK_DIR}/graded.mesh graded_bytes)
file(SIZE ${WORK_DIR}/uniform.mesh uniform_bytes)
math(EXPR graded_times_3 "${graded_bytes} * 3")
if(NOT graded_times_3 LESS uniform_bytes)
  message(SEND_ERROR "graded mesh (${graded_bytes} bytes) not 3x smaller than uniform (${uniform_bytes} bytes)")
else()
  message(STATUS "ok: graded ${graded_bytes} bytes vs uniform ${uniform_bytes} bytes")
endif()

# Never silently wrong (issue 13): a cell size larger than the volume loses
# labels 2..5 of mickey; each loss is a warning on stderr (also with --quiet)
# and in the report; --strict makes it exit code 1, the file still written.
expect(0 "warning: label 2 is lost: 16348 voxels \\(volume 16348\\) but no tetrahedron.*label 5 is lost: 27 voxels"
       ${mickey} -o ${WORK_DIR}/lost.mesh --cell-size 1e9 --quiet --report ${WORK_DIR}/lost.json)
file(READ ${WORK_DIR}/lost.json lost_report)
if(NOT lost_report MATCHES "\"warnings\": \\[\"label 2 is lost: 16348 voxels[^]]*label 5 is lost: 27 voxels")
  message(SEND_ERROR "--report: no warnings for the lost labels:\n${lost_report}")
endif()
file(REMOVE ${WORK_DIR}/lost.mesh)
expect(1 "label 4 is lost.*--strict: 4 warnings" ${mickey} -o ${WORK_DIR}/lost.mesh --cell-size 1e9 --strict)
# A budget too small for the labels: every label is kept, and the exceeded
# budget is a warning (the mesh is larger than asked).
# Where the budget raised the interface floor, a smaller --cell-size would
# change nothing: the volume warnings advise a larger budget instead.
expect(0 "label 8: mesh volume [0-9.]+ is [0-9.]+% below its voxel volume 4104 \\(152 voxels; tolerance 10%, try a larger --max-tetrahedra\\)"
       ${DATA_DIR}/totalseg_abdomen_small.nrrd -o ${WORK_DIR}/budget.mesh --max-tetrahedra 30000 --quiet
       --report ${WORK_DIR}/budget.json)
# Its report says how the budget was met and where the time went.
file(READ ${WORK_DIR}/budget.json budget_report)
if(NOT budget_report MATCHES "\"budget_predictions\": [1-9]"
   OR NOT budget_report MATCHES "\"stage_seconds\": {\"sizing_field\": [0-9.e-]+, \"background_mesh\": [0-9.e-]+, \"budget_search\": [0-9.e-]+,")
  message(SEND_ERROR "--report: no budget predictions or stage seconds:\n${budget_report}")
else()
  message(STATUS "ok: --report gives budget_predictions and stage_seconds")
endif()
expect(0 "warning: the tetrahedron budget of 500 \\(--max-tetrahedra\\) cannot be met without losing labels"
       ${mickey} -o ${WORK_DIR}/budget.mesh --max-tetrahedra 500 --quiet)
file(REMOVE ${WORK_DIR}/budget.mesh)
if(NOT EXISTS ${WORK_DIR}/lost.mesh)
  message(SEND_ERROR "--strict: the mesh was not written")
endif()
# Within 10% no warning and --strict exits 0: labels 1-4 at the default cell
# size (label 5, a 3x3x3-voxel cube, is left out: at coarse cells it is off
# by more than 10%).
execute_process(COMMAND ${CLEAVE3} ${mickey} -o ${WORK_DIR}/fine.mesh --strip 5 --strict --quiet
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
  message(SEND_ERROR "--strict on labels within 10%: exit ${rc} (expected 0), stderr '${err}' (expected none)")
endif()

# The quality pass (issue #11): one summary line on stderr.
expect(0 "--improve: dihedral angles \\[[0-9.]+, [0-9.]+\\] -> \\[[0-9.]+, [0-9.]+\\] degrees, [0-9]+ vertices moved"
       ${mickey} -o ${WORK_DIR}/improved.mesh --improve --cell-size 2 --threads 1)
expect(0 "--improve.*--threads N" --help)
