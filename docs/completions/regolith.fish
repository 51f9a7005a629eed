# Print an optspec for argparse to handle cmd's options that are independent of any subcommand.
function __fish_regolith_global_optspecs
    string join \n h/help V/version
end

function __fish_regolith_needs_command
    # Figure out if the current invocation already has a command.
    set -l cmd (commandline -opc)
    set -e cmd[1]
    argparse -s (__fish_regolith_global_optspecs) -- $cmd 2>/dev/null
    or return
    if set -q argv[1]
        # Also print the command, so this can be used to figure out what it is.
        echo $argv[1]
        return 1
    end
    return 0
end

function __fish_regolith_using_subcommand
    set -l cmd (__fish_regolith_needs_command)
    test -z "$cmd"
    and return 1
    contains -- $cmd[1] $argv
end

complete -c regolith -n "__fish_regolith_needs_command" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_needs_command" -s V -l version -d 'Print version'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "run" -d 'Run a scenario (a TOML file or a built-in name) and write its run directory'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "state" -d 'Save the state of a finished run at one moment (start other runs from it)'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "sweep" -d 'Run a parametric study: one case per combination of a sweep file\'s values'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "calibrate" -d 'Fit scenario parameters to measured targets (Sobol screening, then CMA-ES)'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "optimize" -d 'Search a design: an objective from summary figures under constraints (CMA-ES)'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "scenario" -d 'List or print the built-in scenarios'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "bench" -d 'Time the peer benchmark bed (the LAMMPS comparison bed of bench/)'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "validate" -d 'Run the analytic verification suite (all cases or one)'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "render" -d 'Pictures and animations of a finished run: forces/, plots/, chains.csv'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "photoelastic" -d 'Synthetic photoelastic pictures of a run, G^2 of images, and its calibration'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "experiment" -d 'Measured data: import motor logs, tracked positions and solved photoelastic forces'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "compare" -d 'A run or sweep beside imported experiments: compare.png, compare.json, compare.csv'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "report" -d 'The browser page of a run, sweep, calibration or comparison: DIR/report.html'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "docs" -d 'Write the generated reference pages: CLI reference, man pages, shell completions'
complete -c regolith -n "__fish_regolith_needs_command" -f -a "rft" -d 'Granular resistive force theory: predict a scenario, calibrate maps from the DEM'
complete -c regolith -n "__fish_regolith_using_subcommand run" -l out -d 'Run directory (default: runs/<scenario name>). An existing one is replaced only if it is empty or a previous run directory; a file, a symbolic link or another directory is refused' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand run" -l threads -d 'Worker threads, 1 to 1024 (default: all cores). Results are identical for any count' -r
complete -c regolith -n "__fish_regolith_using_subcommand run" -l set -d 'Override a scenario key, e.g. --set bed.length=0.2 (value read as TOML)' -r
complete -c regolith -n "__fish_regolith_using_subcommand run" -l resume -d 'Continue the killed run of this --out from its last checkpoint (output.checkpoint)' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand run" -s q -l quiet -d 'No progress output'
complete -c regolith -n "__fish_regolith_using_subcommand run" -l check -d 'Run nothing: load and check the scenario and --out, print the resolved plan'
complete -c regolith -n "__fish_regolith_using_subcommand run" -l no-bed-cache -d 'Settle the bed anew instead of starting from the bed cache (~/.cache/regolith/beds or $REGOLITH_CACHE/beds), and store nothing there'
complete -c regolith -n "__fish_regolith_using_subcommand run" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand state; and not __fish_seen_subcommand_from save" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand state; and not __fish_seen_subcommand_from save" -f -a "save" -d 'Write the state of a finished run at one moment into a file'
complete -c regolith -n "__fish_regolith_using_subcommand state; and __fish_seen_subcommand_from save" -l at -d 'The moment: settled (end of the settle phase), end, or a simulated time [s]' -r
complete -c regolith -n "__fish_regolith_using_subcommand state; and __fish_seen_subcommand_from save" -l out -d 'The state file to write' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand state; and __fish_seen_subcommand_from save" -l threads -d 'Worker threads, 1 to 1024 (default: all cores), when the run is made again' -r
complete -c regolith -n "__fish_regolith_using_subcommand state; and __fish_seen_subcommand_from save" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand sweep" -l out -d 'Output directory (default: sweeps/<sweep file name>). An existing one must be empty or a previous sweep\'s; a file, a symbolic link or another directory is refused' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand sweep" -l jobs -d 'Cases run at a time; they share the threads' -r
complete -c regolith -n "__fish_regolith_using_subcommand sweep" -l threads -d 'Threads of all jobs together, 1 to 1024 (default: all cores)' -r
complete -c regolith -n "__fish_regolith_using_subcommand sweep" -l shard -d 'Run only the I-th of N slices of the cases (cluster job arrays), e.g. --shard 2/8' -r
complete -c regolith -n "__fish_regolith_using_subcommand sweep" -l collect -d 'Run nothing: rebuild summary.csv and the plots from the finished cases (after shards)'
complete -c regolith -n "__fish_regolith_using_subcommand sweep" -l list -d 'Run nothing: list the cases and whether each is finished'
complete -c regolith -n "__fish_regolith_using_subcommand sweep" -s q -l quiet -d 'No progress output'
complete -c regolith -n "__fish_regolith_using_subcommand sweep" -l no-bed-cache -d 'Settle every case\'s bed anew instead of sharing settled beds through the bed cache (~/.cache/regolith/beds or $REGOLITH_CACHE/beds)'
complete -c regolith -n "__fish_regolith_using_subcommand sweep" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand calibrate" -l out -d 'Output directory (default: calibrations/<file name>); an existing one is resumed' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand calibrate" -l jobs -d 'Runs at a time; they share the threads' -r
complete -c regolith -n "__fish_regolith_using_subcommand calibrate" -l threads -d 'Threads of all jobs together, 1 to 1024 (default: all cores)' -r
complete -c regolith -n "__fish_regolith_using_subcommand calibrate" -l shard -d 'Run only the I-th of N slices of the current generation\'s runs, then stop' -r
complete -c regolith -n "__fish_regolith_using_subcommand calibrate" -l collect -d 'Run nothing: score the generation that the shards ran, save the state, write outputs'
complete -c regolith -n "__fish_regolith_using_subcommand calibrate" -s q -l quiet -d 'No progress output'
complete -c regolith -n "__fish_regolith_using_subcommand calibrate" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand optimize" -l out -d 'Output directory (default: calibrations/<file name>); an existing one is resumed' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand optimize" -l jobs -d 'Runs at a time; they share the threads' -r
complete -c regolith -n "__fish_regolith_using_subcommand optimize" -l threads -d 'Threads of all jobs together, 1 to 1024 (default: all cores)' -r
complete -c regolith -n "__fish_regolith_using_subcommand optimize" -l shard -d 'Run only the I-th of N slices of the current generation\'s runs, then stop' -r
complete -c regolith -n "__fish_regolith_using_subcommand optimize" -l collect -d 'Run nothing: score the generation that the shards ran, save the state, write outputs'
complete -c regolith -n "__fish_regolith_using_subcommand optimize" -s q -l quiet -d 'No progress output'
complete -c regolith -n "__fish_regolith_using_subcommand optimize" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand scenario; and not __fish_seen_subcommand_from list print" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand scenario; and not __fish_seen_subcommand_from list print" -f -a "list" -d 'Names of the built-in scenarios'
complete -c regolith -n "__fish_regolith_using_subcommand scenario; and not __fish_seen_subcommand_from list print" -f -a "print" -d 'A built-in scenario as a complete, commented TOML file'
complete -c regolith -n "__fish_regolith_using_subcommand scenario; and __fish_seen_subcommand_from list" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand scenario; and __fish_seen_subcommand_from print" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand bench" -l grains -d 'Number of grains (a sqrt(N) x sqrt(N) hexagonal bed)' -r
complete -c regolith -n "__fish_regolith_using_subcommand bench" -l steps -d 'Steps to time' -r
complete -c regolith -n "__fish_regolith_using_subcommand bench" -l threads -d 'Worker threads, 1 to 1024 (default: all cores)' -r
complete -c regolith -n "__fish_regolith_using_subcommand bench" -l integrator -d 'Integrator' -r
complete -c regolith -n "__fish_regolith_using_subcommand bench" -l json -d 'Print one JSON object instead of key=value lines'
complete -c regolith -n "__fish_regolith_using_subcommand bench" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand validate" -l threads -d 'Worker threads, 1 to 1024 (default: all cores)' -r
complete -c regolith -n "__fish_regolith_using_subcommand validate" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand render" -l stride -d 'Draw every N-th frame (1: all)' -r
complete -c regolith -n "__fish_regolith_using_subcommand render" -l threshold -d 'Smallest force drawn in the direction pictures [N]' -r
complete -c regolith -n "__fish_regolith_using_subcommand render" -l scale -d 'Colour scale of the force pictures: run (one maximum for the whole run, so frames and the animation compare), frame (each frame\'s own maximum) or a maximum force [N]' -r
complete -c regolith -n "__fish_regolith_using_subcommand render" -l threads -d 'Worker threads, 1 to 1024 (default: all cores)' -r
complete -c regolith -n "__fish_regolith_using_subcommand render" -s q -l quiet -d 'No summary output'
complete -c regolith -n "__fish_regolith_using_subcommand render" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and not __fish_seen_subcommand_from render g2 calibrate solve" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and not __fish_seen_subcommand_from render g2 calibrate solve" -f -a "render" -d 'Pictures of a run\'s frames as a circular polariscope and camera would record them: photoelastic/NNNNNN.png, the ground truth NNNNNN.json beside each, animation.gif'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and not __fish_seen_subcommand_from render g2 calibrate solve" -f -a "g2" -d 'G^2 per disk (and per contact) of images: synthetic or real, PNG, JPEG or TIFF'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and not __fish_seen_subcommand_from render g2 calibrate solve" -f -a "calibrate" -d 'The G^2 = a F + b line of diametric loads, or G^2 against the DEM\'s force sums of a rendered run'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and not __fish_seen_subcommand_from render g2 calibrate solve" -f -a "solve" -d 'Contact forces from fringes: every disk fitted (given centres), both sides of each contact reconciled; scored against the ground truth of rendered frames'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l frames -d 'Frames to render: all, last, or numbers and ranges such as 0,4,10-12' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l fsigma -d 'Fringe value [N/m per fringe] (photoelastic.fsigma)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l px-per-m -d 'Pixels per metre (photoelastic.px_per_m)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l px-per-radius -d 'Pixels per mean grain radius when --px-per-m is not given (photoelastic.px_per_radius)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l supersample -d 'Samples per pixel along each axis, 1 to 8 (photoelastic.supersample)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l blur -d 'Gaussian blur [px] (photoelastic.blur)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l vignetting -d 'Light lost in the corners, 0 to 1 (photoelastic.vignetting)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l noise -d 'Gaussian noise, fraction of full scale (photoelastic.noise)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l seed -d 'Seed of the noise (photoelastic.seed)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l colour -d 'red_green, mono or white (photoelastic.colour)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l field -d 'dark or bright (photoelastic.field)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l contact-width -d 'point or overlap (photoelastic.contact_width)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l view -d 'bed, zoom, or x0,x1,y0,y1 in metres (photoelastic.view)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l out -d 'Directory of the pictures (default: RUN_DIR/photoelastic); replaced whole, so a re-render of a few frames into another directory leaves the full set as it is' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -l threads -d 'Worker threads, 1 to 1024 (default: all cores). Pictures are identical for any count' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -s q -l quiet -d 'No progress or summary output'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from render" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from g2" -l centers -d 'Disk centres in pixels: PEGS\'s `x y r edge` text, a CSV with x, y, r columns, or a ground-truth JSON of `regolith photoelastic render`. Default: the JSON beside each image (same name, .json)' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from g2" -l channel -d 'Channel of the fringes: auto (green of colour images, the grey of grey ones), red, green, blue or grey' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from g2" -l contact-gap -d 'Largest gap between two rims that counts as a contact [px] (centres without contacts listed; default: 0.15 mean radii)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from g2" -l out -d 'Directory for g2.csv and g2_contacts.csv (default: print the disk table)' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from g2" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l run -d 'A rendered run: plot G^2 of its disks against the DEM\'s force sums instead' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l radius-m -d 'Disk radius [m] of the diametric calibration (the seed\'s 14 mm disks: 0.007)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l radius-px -d 'Disk radius in pixels' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l max-force -d 'Largest diametric force [N] (default: six fringes at the centre, 6 pi D fsigma / 8)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l steps -d 'Forces rendered, evenly from max-force / steps to max-force' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l out -d 'Output directory (default: photoelastic_calibration, or the run\'s photoelastic/)' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l fsigma -d 'Fringe value [N/m per fringe] (photoelastic.fsigma)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l px-per-m -d 'Pixels per metre (photoelastic.px_per_m)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l px-per-radius -d 'Pixels per mean grain radius when --px-per-m is not given (photoelastic.px_per_radius)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l supersample -d 'Samples per pixel along each axis, 1 to 8 (photoelastic.supersample)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l blur -d 'Gaussian blur [px] (photoelastic.blur)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l vignetting -d 'Light lost in the corners, 0 to 1 (photoelastic.vignetting)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l noise -d 'Gaussian noise, fraction of full scale (photoelastic.noise)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l seed -d 'Seed of the noise (photoelastic.seed)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l colour -d 'red_green, mono or white (photoelastic.colour)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l field -d 'dark or bright (photoelastic.field)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l contact-width -d 'point or overlap (photoelastic.contact_width)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -l view -d 'bed, zoom, or x0,x1,y0,y1 in metres (photoelastic.view)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from calibrate" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l centers -d 'Disk centres in pixels (PEGS\'s text, CSV or JSON; default: the JSON beside each image)' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l radius-range -d 'Find the disks by the circular Hough transform with radii MIN to MAX [px] (repeat for each size class); without it, the centres come from --centers or the JSON beside' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l fsigma -d 'Fringe value [N/m per fringe] (default: the ground truth\'s, else 140)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l px-per-m -d 'Pixels per metre (default: the ground truth\'s; required otherwise)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l supersample -d 'Samples per pixel along each axis in the model (as the camera\'s supersampling)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l contact-gap -d 'Largest rim gap of a contact [px] (default: 0.15 mean radii)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l contact-g2 -d 'Keep a candidate contact where the G^2 near it is at least this fraction of the mean disk G^2 on both disks' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l wall-g2 -d 'Find wall and body contacts: peaks of the contact-disc G^2 along a disk\'s rim of at least this many times the disk\'s G^2, away from its disks ("off": none)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l gravity -d 'Which way the disks\' weight pulls in the picture (a vertical cell: down), a force the contacts balance besides each other; off: they balance alone (a table-top cell)' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l channel -d 'Fringe channel: auto, red, green, blue or grey' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l show-disk -d 'Which disk\'s fit to picture beside its pixels in each frame (`disk_fit_NNN.png`: observed, fitted, difference): its number in particles.csv\'s `disk` column, `worst` (the largest residual) or `none`' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l out -d 'Output directory' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l threads -d 'Worker threads, 1 to 1024 (default: all cores). Results are identical for any count' -r
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -l independent -d 'The images are separate pictures, not frames of one sequence: no tracking and no warm start from the image before'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -s q -l quiet -d 'No progress or summary output'
complete -c regolith -n "__fish_regolith_using_subcommand photoelastic; and __fish_seen_subcommand_from solve" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and not __fish_seen_subcommand_from import" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and not __fish_seen_subcommand_from import" -f -a "import" -d 'Import measured logs as an experiment directory (timeseries.csv, source.json)'
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l out -d 'Experiment directory (default: experiments/<first file\'s name>)' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l bed -d 'DEM bed it belongs to (default: motor pendulum, track wheel, photoelastic any)' -r -f -a "pendulum\t'The pendulum (section 4.3): the torque goes to `torque`'
wheel\t'The wheel (section 4.2): the torque goes to `torque_input`'"
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l time-col -d 'Time column (default: `t`, `time`, ...)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l torque-col -d 'Motor torque column (default: `torque`, `motor_torque`, ...)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l current-col -d 'Motor current column (default: `current`, ...), used without a torque column' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l speed-col -d 'Motor speed column (default: `speed`, `motor_speed`, ...)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l angle-col -d 'Encoder angle column (default: `angle`, `encoder`, ...), on the output shaft' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l gear-ratio -d 'Gear reduction, motor turns per output turn (the seed\'s Maxon head: 128)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l efficiency -d 'Gearbox efficiency in (0, 1] (the seed\'s maximum: 0.59)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l torque-constant -d 'Motor torque constant [N m/A], for current logs' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l impact-angle -d 'Impact where the encoder angle first reaches this value [rad] (the seed measures it from the impact point: 0)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l k -d 'Without an encoder: impact at the first torque sample above the baseline\'s mean + k sigma (5: a false trigger on Gaussian noise about once in 3.5 million samples)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l baseline -d 'Baseline of the torque criterion: the log\'s first T seconds (default: its first 10 %)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l x-col -d 'x position columns (repeatable; default: `x`, `x_*`, `xN`, averaged)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l y-col -d 'y position columns, as --x-col' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l px-per-m -d 'Pixels per metre, for positions in px' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l sg-window -d 'Savitzky-Golay window of the velocity [samples, odd]' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l sg-order -d 'Savitzky-Golay polynomial order of the velocity' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l omega -d 'Wheel angular speed [rad/s], for the slip (Eq. 3.4)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l radius -d 'Wheel radius [m], for the slip' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l threshold -d 'High-force disk threshold [N] (the DEM\'s observe.high_force default)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l frame-interval -d 'Time between photoelastic frames [s] (the seed\'s 1000 fps)' -r
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -l no-impact -d 'No impact: tau_0 = 0, repeats aligned at their first samples'
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -s q -l quiet -d 'No summary output'
complete -c regolith -n "__fish_regolith_using_subcommand experiment; and __fish_seen_subcommand_from import" -s h -l help -d 'Print help (see more with \'--help\')'
complete -c regolith -n "__fish_regolith_using_subcommand compare" -l align -d 'Alignment (default: impact where the run and every experiment have one, else start)' -r -f -a "impact\t't = 0 at the impact (the DEM\'s summary `impact_time`, the experiment\'s `source.json`)'
start\t't = 0 at each series\' first sample'"
complete -c regolith -n "__fish_regolith_using_subcommand compare" -l window -d 'Time window T0,T1 [s] on the aligned axis (default: the span both cover)' -r
complete -c regolith -n "__fish_regolith_using_subcommand compare" -l out -d 'Output directory (default: RUN_DIR/compare)' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand compare" -s q -l quiet -d 'No table on stdout'
complete -c regolith -n "__fish_regolith_using_subcommand compare" -s h -l help -d 'Print help (see more with \'--help\')'
complete -c regolith -n "__fish_regolith_using_subcommand report" -s q -l quiet -d 'No summary line'
complete -c regolith -n "__fish_regolith_using_subcommand report" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand docs" -l out -d 'The guide\'s folder: its src/cli.md, src/keys.md, man/ and completions/ are (re)written' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand docs" -l parse -d 'Only check that ARGS parse as a regolith command line (the guide\'s examples test)' -r
complete -c regolith -n "__fish_regolith_using_subcommand docs" -l check -d 'Write nothing; exit 1 naming every page that differs from what this binary makes'
complete -c regolith -n "__fish_regolith_using_subcommand docs" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand rft; and not __fish_seen_subcommand_from predict calibrate" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand rft; and not __fish_seen_subcommand_from predict calibrate" -f -a "predict" -d 'Predict a scenario\'s run with RFT: timeseries.csv and summary.json as the DEM writes'
complete -c regolith -n "__fish_regolith_using_subcommand rft; and not __fish_seen_subcommand_from predict calibrate" -f -a "calibrate" -d 'Measure a medium\'s RFT maps with the DEM and fit them: rft.toml, maps.csv, maps.png'
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from predict" -l model -d 'The medium\'s maps: an rft.toml written by `regolith rft calibrate`' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from predict" -l zeta -d 'The generic form of Li et al. (2013) with this scale factor [N/m^3]' -r
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from predict" -l element -d 'Longest outline element [m] (default: the scenario\'s grain radius)' -r
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from predict" -l dt -d 'Time step [s] (default: RFT\'s own step, from the element speeds, the free motion\'s stiffness and output.interval; see the guide\'s RFT page)' -r
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from predict" -l set -d 'Override a scenario key, e.g. --set control.slip=0.4 (value read as TOML)' -r
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from predict" -l out -d 'Run directory (default: runs/<scenario name>_rft)' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from predict" -l all -d 'Use the all-coefficient fit of --model (its [all] table) instead of the scale fit'
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from predict" -s q -l quiet -d 'No summary output'
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from predict" -s h -l help -d 'Print help'
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from calibrate" -l out -d 'Output directory (default: runs/<plan name>). A stopped calibration there resumes' -r -F
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from calibrate" -l jobs -d 'Cases run at once (default: all cores)' -r
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from calibrate" -s q -l quiet -d 'No progress output'
complete -c regolith -n "__fish_regolith_using_subcommand rft; and __fish_seen_subcommand_from calibrate" -s h -l help -d 'Print help'
