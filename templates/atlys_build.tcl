# {{ header }}
#
# Xilinx ISE 14.7 build of `{{ top }}` for {{ device }}{{ speed }}-{{ package }}:
#   xtclsh build.tcl      (or: make)
# Synthesis (XST), implementation (translate, map, place & route), bitgen.

set top "{{ top }}"
set proj "{{ top }}.xise"

if {[file exists $proj]} {
    file delete -force $proj
}
project new $proj
project set family "{{ family }}"
project set device "{{ device }}"
project set package "{{ package }}"
project set speed "{{ speed }}"
project set top_level_module_type "HDL"
project set synthesis_tool "XST (VHDL/Verilog)"
project set simulator "ISim (VHDL/Verilog)"
project set "Preferred Language" "Verilog"
project set "Enable Message Filtering" "false"

{% for f in sources -%}
xfile add "{{ f }}"
{% endfor -%}
xfile add "{{ ucf }}"
project set top "{{ top }}"

project set "Optimization Goal" "Speed" -process "Synthesize - XST"
# Flatten: the cores' per-tap constants must fold across module boundaries.
project set "Keep Hierarchy" "No" -process "Synthesize - XST"
project set "Generate Detailed MAP Report" "true" -process "Map"
project set "Create Binary Configuration File" "true" -process "Generate Programming File"
project set "Unused IOB Pins" "Pull Down" -process "Generate Programming File"

foreach step {"Synthesize - XST" "Implement Design" "Generate Programming File"} {
    process run $step
    set status [process get $step status]
    if {$status ne "up_to_date" && $status ne "warnings"} {
        puts "ERROR: $step: $status"
        project close
        exit 1
    }
}
puts "bitstream: $top.bit"
project close
