// {{ header }}
//
// Self-checking testbench for {{ top }} ({{ width }} x {{ height }}, {{ channels }} channel(s)):
// drives {{ frames }} frame(s) with the raster timing below (input lines at the start
// of each {{ line_period }}-cycle line, {{ frame_lines }} lines a frame), compares every
// output pixel in order with the golden frames and prints PASS or the first FAIL.
//
// Stimulus and golden frames are one {{ dw }}-bit hex word per pixel, raster order,
// frame after frame (R in the top byte). They are made at test time, not stored:
//   refocus-hdl generate --tb-data DIR [same parameters as the core]
// Run it with Verilator 5:
//   $ verilator --binary --timing -Wno-fatal --top-module {{ top }}_tb
//       testbench/{{ top }}_tb.v hdl_out/{{ top }}.v
//   $ ./obj_dir/V{{ top }}_tb +input=DIR/input.hex +golden=DIR/golden.hex
// or with Icarus:
//   $ iverilog -g2005 -o tb.vvp testbench/{{ top }}_tb.v hdl_out/{{ top }}.v
//   $ vvp -n tb.vvp +input=DIR/input.hex +golden=DIR/golden.hex
`timescale 1ns / 1ps
`default_nettype none
module {{ top }}_tb;
  localparam W = {{ width }};
  localparam H = {{ height }};
  localparam LINE = {{ line_period }};
  localparam LINES = {{ frame_lines }};
  localparam FRAMES = {{ frames }};
  localparam N = W * H;
  // Cycles after the last input before giving up on outputs.
  localparam DRAIN = {{ drain }};

  reg clock = 1'b0;
  reg reset = 1'b1;
  reg in_valid = 1'b0;
  reg in_sof = 1'b0;
  reg [{{ dw - 1 }}:0] in_data = {{ dw }}'d0;
{%- if multi %}
  reg [3:0] shift_sel = 4'd0;
{%- endif %}
  wire out_valid;
  wire out_sof;
  wire [{{ dw - 1 }}:0] out_data;

  {{ top }} dut (
    .clock(clock),
    .reset(reset),
    .in_valid(in_valid),
    .in_sof(in_sof),
    .in_data(in_data),
{%- if multi %}
    .shift_sel(shift_sel),
{%- endif %}
    .out_valid(out_valid),
    .out_sof(out_sof),
    .out_data(out_data)
  );

  reg [{{ dw - 1 }}:0] stim [0:FRAMES * N - 1];
  reg [{{ dw - 1 }}:0] gold [0:FRAMES * N - 1];
  reg [1023:0] in_path;
  reg [1023:0] gold_path;
  integer seen = 0;
  integer errors = 0;
  integer f, y, x, c;

  always #5 clock = ~clock;

  // Checker: every valid output, in raster order, frame after frame.
  always @(posedge clock) begin
    if (!reset && out_valid) begin
      if (seen >= FRAMES * N) begin
        if (errors == 0) $display("FAIL extra output pixel after %0d", seen);
        errors = errors + 1;
      end else if (out_data !== gold[seen] || out_sof !== (seen % N == 0)) begin
        if (errors == 0)
          $display("FAIL frame %0d pixel (x=%0d, y=%0d): expected %h sof %0d, got %h sof %0d",
                   seen / N, seen % W, (seen % N) / W, gold[seen], seen % N == 0, out_data, out_sof);
        errors = errors + 1;
      end
      seen = seen + 1;
    end
  end

  initial begin
    if (!$value$plusargs("input=%s", in_path)) in_path = "input.hex";
    if (!$value$plusargs("golden=%s", gold_path)) gold_path = "golden.hex";
    $readmemh(in_path, stim);
    $readmemh(gold_path, gold);
    repeat (4) @(negedge clock);
    reset = 1'b0;
    repeat (4) @(negedge clock);
    for (f = 0; f < FRAMES; f = f + 1) begin
      for (y = 0; y < LINES; y = y + 1) begin
        for (x = 0; x < LINE; x = x + 1) begin
          in_valid = (y < H) && (x < W);
          in_sof = (y == 0) && (x == 0);
          in_data = ((y < H) && (x < W)) ? stim[f * N + y * W + x] : {{ dw }}'d0;
          @(negedge clock);
        end
      end
    end
    in_valid = 1'b0;
    in_sof = 1'b0;
    for (c = 0; c < DRAIN && seen < FRAMES * N; c = c + 1) @(negedge clock);
    if (seen != FRAMES * N) begin
      $display("FAIL %0d of %0d output pixels", seen, FRAMES * N);
    end else if (errors == 0) begin
      $display("PASS %0d frames, %0d pixels bit-exact", FRAMES, seen);
    end else begin
      $display("FAIL %0d mismatching pixels", errors);
    end
    $finish;
  end
endmodule
`default_nettype wire
