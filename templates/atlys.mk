# {{ header }}
#
# Builds {{ top }}.bit with Xilinx ISE ({{ device }}{{ speed }}-{{ package }}).
XTCLSH ?= xtclsh

all: {{ top }}.bit

{{ top }}.bit:{% for f in sources %} {{ f }}{% endfor %} {{ ucf }} build.tcl
	$(XTCLSH) build.tcl

clean:
	rm -rf {{ top }}.xise {{ top }}.gise {{ top }}.bit {{ top }}.bin _xmsgs iseconfig xst \
	       _ngo xlnx_auto_0_xdb *.ncd *.ngd *.ngc *.pcf *.bld *.map *.mrp *.par *.twr *.twx \
	       *.xrpt *.syr *.srp *.lso *.prj *.xst *.ngr *.unroutes *.xpi *.ptwx *.pad *.csv \
	       *.bgn *.drc *.ut *.html *.xml *_summary.html *.cmd_log *.stx

.PHONY: all clean
