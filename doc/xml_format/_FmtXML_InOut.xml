<?xml version="1.0" encoding="UTF-8" ?>
<!--
  pysphys annotated template: open boundaries (inlets / outlets), 2-D, current (v5.4) format.

  What this file is
    A complete, valid case (tests/unit/test_templates.py checks it with `pysphys validate`) that shows
    every element and attribute of <execution><special><inout> that applies to 2-D cases. Each zone
    below demonstrates one way to define a buffer; together they are a reference, not a sensible
    flow: several line zones sit inside the fluid box. For cases that run, see examples/inletoutlet/.
    The 3-D shapes (box, circle, rotateaxis, rotateadv, jetcircle) are in _FmtXML_InOut3D.xml and the
    2018 names (convertfluid, userefilling, zbottom, ...) in _FmtXML_BoundCorr.xml.

  Conventions used in the comments
    name (type, default)    an attribute; "required" when it has no default
    [a|b|c]                 the allowed values
    A buffer zone is a set of reference points (layer 0) plus the unit direction n that points from
    the buffer INTO the fluid. The buffer is `layers` rows of particles spaced dp behind layer 0;
    the open-boundary plane lies dp/2 in front of layer 0, on the fluid side.
    Every element accepts comment="..." and units_comment="..."; an element whose name starts with
    "_" is a comment; active="false" (or "0") on <inout> or <inoutzone> switches it off.
-->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
            <rhopgradient value="2" />
            <hswl value="0" auto="true" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <coefh value="1.0" />
            <cflnumber value="0.2" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <definition dp="0.05">
                <pointmin x="-1" y="0" z="-0.5" />
                <pointmax x="9" y="0" z="3" />
            </definition>
            <commands>
                <mainlist>
                    <!-- the water: a 4 m x 1 m box -->
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-1" z="0" />
                        <size x="4" y="2" z="1" />
                    </drawbox>
                    <!-- zone templates for <particles mkfluid=...>: faces of the same box drawn with
                         another mkfluid overwrite the water on that face -->
                    <setmkfluid mk="1" />
                    <drawbox>
                        <boxfill>left</boxfill>
                        <point x="0" y="-1" z="0" />
                        <size x="4" y="2" z="1" />
                    </drawbox>
                    <setmkfluid mk="2" />
                    <drawbox>
                        <boxfill>right</boxfill>
                        <point x="0" y="-1" z="0" />
                        <size x="4" y="2" z="1" />
                    </drawbox>
                    <!-- the bed -->
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-0.5" y="-1" z="-0.2" />
                        <size x="9" y="2" z="0.2" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
    </casedef>
    <execution>
        <special>
            <!--
              <inout active=(bool, true)>   the open-boundary configuration (at most 16 zones).
                Allowed children: memoryresize, useboxlimit, determlimit, extrapolatemode,
                refillingrate, inoutzone. The 2018 attributes reuseids= and resizetime= are accepted
                and ignored; <userefilling> here is the 2018 form (see _FmtXML_BoundCorr.xml).
            -->
            <inout>
                <!-- memoryresize: room for new particles, as multiples of the particles of all full
                     buffers (first-layer points x layers).
                     size0 (float >= 0, 2.0): reserved at start.  size (float >= 0, 4.0): added at
                     each later resize; size="0" forbids resizing (the run stops when it is full). -->
                <memoryresize size0="2" size="4" />
                <!-- useboxlimit value (bool, true): test fluid for entry into a zone only inside the
                     zone's axis-aligned bounding box and outside the "free box".
                     <freecentre x y z> (m, default: centre of the simulation domain): a point outside
                     every zone box; the largest box around it that touches no zone is skipped. -->
                <useboxlimit value="true">
                    <freecentre x="2" y="0" z="0.5" />
                </useboxlimit>
                <!-- determlimit value (float, 1e+3): determinant threshold of the corrected ghost-node
                     extrapolation. 1e-3 gives first order (linear fields reproduced); 1e+3 forces
                     zeroth order (Shepard average). -->
                <determlimit value="1e-3" />
                <!-- extrapolatemode value [1|2|3] (1): 1 fast single precision (GPU only; the CPU
                     and pysphys use 2), 2 single, 3 double. pysphys always computes in float64. -->
                <extrapolatemode value="2" />
                <!-- refillingrate value (int >= 0, 10): the advanced refilling (refilling=2) runs
                     every N steps; 0 = every step. -->
                <refillingrate value="10" />

                <!--
                  <inoutzone active=(bool, true)>: one buffer. Required children: refilling,
                  inputtreatment, layers, zone2d (zone3d in 3-D), imposevelocity. Optional:
                  imposerhop (default mode 0), imposezsurf (default: no free-surface level).

                    refilling value      [0|1|2] required
                        0 simple full: every buffer particle that becomes fluid is replaced;
                        1 simple below zsurf: replaced only when it crossed at or below zsurf;
                        2 advanced: the buffer is refilled by scanning its reference points (needed
                          when the flow reverses; slow, see refillingrate).
                    inputtreatment value [0|1|2] required: fluid that enters the buffer is
                        0 left alone, 1 converted to buffer (needed by outlets), 2 removed (inlets).
                    layers value         (int 1..250) required: buffer rows; width W = layers*dp.
                        Use at least the kernel support 2h/dp (4 rows for hdp = 2 or coefh = 1).

                  Consistency rules (checked by `pysphys validate`): the behaviour of a zone is
                  Inlet (all imposed velocities >= 0), Outlet (all <= 0), Reverse (both signs) or
                  Unknown (extrapolated or interpolated velocity).
                    Reverse needs refilling 2 and inputtreatment 1; Outlet needs inputtreatment 1;
                    imposerhop 1 needs imposezsurf; zsurf mode 1 or 2 cannot use refilling 1, nor
                    refilling 0 with remove=true; jetcircle and flowvelocity need zsurf fixed or
                    undefined; calculated zsurf needs a horizontal direction.
                -->

                <!-- ZONE 0: inlet on the left face of the water box, uniform fixed speed -->
                <inoutzone>
                    <refilling value="0" />
                    <inputtreatment value="2" />
                    <layers value="4" />
                    <!--
                      <zone2d>: exactly one shape, <particles> or <line>.
                      <particles mkfluid (int, required) direction [top|bottom|left|right|back|front|
                          custom] (required, case-insensitive)>: layer 0 = the particles that GenCase
                          made with that mkfluid (they are removed at start and only give the points).
                          Keywords: top +z, bottom -z, right +x, left -x, back +y, front -y.
                          The points must be on one line orthogonal to n (within 0.01 dp).
                          Children: <direction x z> (only with custom), <rotate>.
                    -->
                    <zone2d>
                        <particles mkfluid="1" direction="right" />
                    </zone2d>
                    <!--
                      <imposevelocity mode [0|1|2|3] (0)>: velocity of the buffer particles along n.
                        0 fixed, 1 variable in time, 2 extrapolated from the fluid (ghost nodes),
                        3 interpolated from a grid file (see ZONE 11 comment).
                      mode 0 takes exactly one profile:
                        <velocity v>                          uniform, v in m/s (negative: outflow)
                        <velocity2 v v2 z z2>                 linear in ABSOLUTE z through (z,v),(z2,v2)
                        <velocity3 v v2 v3 z z2 z3>           parabola through three (z, v) points
                        <jetcircle v distance radius>         3-D circle zones only
                    -->
                    <imposevelocity mode="0">
                        <velocity v="1.0" units_comment="m/s" />
                    </imposevelocity>
                    <!-- <imposerhop mode [0|1|2] (0)/>: density of the buffer particles:
                         0 rhop0; 1 hydrostatic below zsurf (needs imposezsurf); 2 extrapolated
                         from the fluid. It has no children (2018 zsurf/zbottom children refused). -->
                    <imposerhop mode="0" />
                </inoutzone>

                <!-- ZONE 1: outlet on the right face, custom direction, everything extrapolated -->
                <inoutzone>
                    <refilling value="0" />
                    <inputtreatment value="1" />
                    <layers value="4" />
                    <zone2d>
                        <particles mkfluid="2" direction="custom">
                            <!-- <direction x z>: only with direction="custom"; normalised by pysphys -->
                            <direction x="-1" z="0" />
                        </particles>
                    </zone2d>
                    <!-- mode 2: no children (any child is ignored) -->
                    <imposevelocity mode="2" />
                    <imposerhop mode="2" />
                </inoutzone>

                <!-- ZONE 2: a line zone, linear profile, hydrostatic density under a fixed level -->
                <inoutzone>
                    <refilling value="1" />
                    <inputtreatment value="2" />
                    <layers value="4" />
                    <!--
                      <line> (2-D only): <point x z/> and <point2 x z/> (required), <direction x z/>
                        (optional; default = the left normal of point->point2, i.e. (-dz, dx)),
                        <rotate> (optional). Points: n = floor(L/dp), plus one when the remainder
                        exceeds 0.95 dp (spacing L/n then), n+1 points from point towards point2.
                    -->
                    <zone2d>
                        <line>
                            <point x="0.5" z="0" />
                            <point2 x="0.5" z="1" />
                            <direction x="1" z="0" />
                        </line>
                    </zone2d>
                    <imposevelocity mode="0">
                        <velocity2 v="0.2" v2="0.6" z="0" z2="1" />
                    </imposevelocity>
                    <imposerhop mode="1" />
                    <!--
                      <imposezsurf mode [0|1|2]>: the free-surface level of the zone (absent: none;
                        every zone point is active).
                        0 fixed:      <zsurf value (m, required)/>
                        1 variable:   <zsurftimes> of <timevalue time zsurf/>, or <zsurffile file/>
                        2 calculated: <zsurf0 value/> (required), <zsurfmin value/> (default: lowest
                                      zone point), <zsurffit value/> or <zsurffit valuedp/> (m, or in
                                      dp; default valuedp 0.5 in DualSPHysics, 0 in pysphys' model)
                        common:       <remove value (bool, false)/>: delete buffer particles above
                                      zsurf and fluid above zsurf entering the zone;
                                      <savevtk value (bool, false)/>: InOut_Zsurf_XXXX.vtk per PART.
                        <zbottom> (2018) is accepted and ignored: the bottom is the lowest zone point.
                    -->
                    <imposezsurf mode="0">
                        <zsurf value="1.0" units_comment="m" />
                        <remove value="false" />
                    </imposezsurf>
                </inoutzone>

                <!-- ZONE 3: a line without <direction> (left normal of point->point2 = +x) rotated
                     by <rotate angle centerx centerz anglesunits>, parabolic profile -->
                <inoutzone>
                    <refilling value="0" />
                    <inputtreatment value="2" />
                    <layers value="4" />
                    <zone2d>
                        <line>
                            <point x="1" z="1" />
                            <point2 x="1" z="0" />
                            <!-- angle (required), centerx/centerz (m, default: the line's point;
                                 (0,0) for <particles>), anglesunits [degrees|radians] (degrees).
                                 Points and direction turn about the y axis. -->
                            <rotate angle="10" centerx="1" centerz="0.5" anglesunits="degrees" />
                        </line>
                    </zone2d>
                    <imposevelocity mode="0">
                        <velocity3 v="0" v2="0.45" v3="0.6" z="0" z2="0.5" z3="1" />
                    </imposevelocity>
                </inoutzone>

                <!-- ZONE 4: a reversing zone (table through zero) with variable zsurf -->
                <inoutzone>
                    <refilling value="2" />
                    <inputtreatment value="1" />
                    <layers value="5" />
                    <zone2d>
                        <line>
                            <point x="1.5" z="0" />
                            <point2 x="1.5" z="1" />
                            <direction x="1" z="0" />
                        </line>
                    </zone2d>
                    <!-- mode 1 takes exactly one of: <velocitytimes> (uniform; <timevalue time v/>),
                         <velocitytimes2> (linear; time v v2 z z2), <velocitytimes3> (parabolic;
                         time v v2 v3 z z2 z3), <velocityfile file/>, <velocityfile2 file/>,
                         <velocityfile3 file/> (columns as the matching timevalue, ';' or ',';
                         path relative to this XML; at least 2 rows). Linear in time between rows,
                         first/last row held outside the table. -->
                    <imposevelocity mode="1">
                        <velocitytimes>
                            <timevalue time="0" v="0.5" />
                            <timevalue time="1" v="0" />
                            <timevalue time="2" v="-0.5" />
                        </velocitytimes>
                    </imposevelocity>
                    <imposerhop mode="2" />
                    <imposezsurf mode="1">
                        <savevtk value="true" />
                        <remove value="true" />
                        <zsurftimes>
                            <timevalue time="0" zsurf="1.0" />
                            <timevalue time="2" zsurf="0.8" />
                        </zsurftimes>
                    </imposezsurf>
                </inoutzone>

                <!-- ZONE 5: linear profile varying in time -->
                <inoutzone>
                    <refilling value="0" />
                    <inputtreatment value="2" />
                    <layers value="4" />
                    <zone2d>
                        <line>
                            <point x="2" z="0" />
                            <point2 x="2" z="1" />
                        </line>
                    </zone2d>
                    <imposevelocity mode="1">
                        <velocitytimes2>
                            <timevalue time="0" v="0" v2="0" z="0" z2="1" />
                            <timevalue time="1" v="0.2" v2="0.6" z="0" z2="1" />
                        </velocitytimes2>
                    </imposevelocity>
                </inoutzone>

                <!-- ZONE 6: parabolic profile varying in time -->
                <inoutzone>
                    <refilling value="0" />
                    <inputtreatment value="2" />
                    <layers value="4" />
                    <zone2d>
                        <line>
                            <point x="2.5" z="0" />
                            <point2 x="2.5" z="1" />
                        </line>
                    </zone2d>
                    <imposevelocity mode="1">
                        <velocitytimes3>
                            <timevalue time="0" v="0" v2="0" v3="0" z="0" z2="0.5" z3="1" />
                            <timevalue time="1" v="0" v2="0.45" v3="0.6" z="0" z2="0.5" z3="1" />
                        </velocitytimes3>
                    </imposevelocity>
                </inoutzone>

                <!-- ZONE 7: uniform speed read from a file (time;v) -->
                <inoutzone>
                    <refilling value="0" />
                    <inputtreatment value="2" />
                    <layers value="4" />
                    <zone2d>
                        <line>
                            <point x="3" z="0" />
                            <point2 x="3" z="1" />
                        </line>
                    </zone2d>
                    <imposevelocity mode="1">
                        <velocityfile file="InOut_velocity.csv" />
                    </imposevelocity>
                </inoutzone>

                <!-- ZONE 8: linear profile from a file (time;v;v2;z;z2) -->
                <inoutzone>
                    <refilling value="0" />
                    <inputtreatment value="2" />
                    <layers value="4" />
                    <zone2d>
                        <line>
                            <point x="3.5" z="0" />
                            <point2 x="3.5" z="1" />
                        </line>
                    </zone2d>
                    <imposevelocity mode="1">
                        <velocityfile2 file="InOut_velocity2.csv" />
                    </imposevelocity>
                </inoutzone>

                <!-- ZONE 9: parabolic profile from a file (time;v;v2;v3;z;z2;z3) -->
                <inoutzone>
                    <refilling value="0" />
                    <inputtreatment value="2" />
                    <layers value="4" />
                    <zone2d>
                        <line>
                            <point x="5" z="0" />
                            <point2 x="5" z="1" />
                        </line>
                    </zone2d>
                    <imposevelocity mode="1">
                        <velocityfile3 file="InOut_velocity3.csv" />
                    </imposevelocity>
                </inoutzone>

                <!-- ZONE 10: a volume flow rate instead of a speed.
                     <flowvelocity active (bool, true) units [l/s|gal/s|gal/min] (l/s) ratio (float,
                     1.0)>: the v values are flow rates; the speed is computed from the number of
                     active layer-0 points and the particle volume ratio*dp^2 (2-D) or ratio*dp^3.
                     Mode 0 or 1 with a uniform (or jetcircle) profile, zsurf fixed or undefined. -->
                <inoutzone>
                    <refilling value="0" />
                    <inputtreatment value="2" />
                    <layers value="4" />
                    <zone2d>
                        <line>
                            <point x="5.5" z="0" />
                            <point2 x="5.5" z="1" />
                        </line>
                    </zone2d>
                    <imposevelocity mode="0">
                        <flowvelocity active="true" units="l/s" ratio="1.0" />
                        <velocity v="2" units_comment="l/s" />
                    </imposevelocity>
                </inoutzone>

                <!-- ZONE 11: extrapolated velocity with a level measured from the fluid (outlet of
                     an open channel). Interpolated velocity (mode 3) would read:
                       <imposevelocity mode="3">
                           <gridveldata file="grid.csv"/>     velocity grid in time and (x, z)
                           <gridposzero x="0" z="0"/>          position of the grid origin (m, 0 0)
                       </imposevelocity>
                     (<gridresetvelz> of older files is dropped: vz is always reset.)
                     grid.csv in DualSPHysics' own layout (';' or ',' separated, '#' comments):
                       fmtversion;grid_dpx;grid_dpz;grid_nx;grid_nz;vars
                       1;0.05;0.02;3;12;velx velz             (1 <= nx <= 30, 1 <= nz <= 1000)
                                                               (a blank line)
                       time;vx_x0_z0;vx_x0_z1;...;vz_x0_z0;...
                       then one row per time (strictly increasing): time, nx*nz vx, then nx*nz vz
                       (with velz), node order x outer, z inner; node (cx, cz) at gridposzero +
                       (cx*dpx, cz*dpz). Bilinear as DualSPHysics: constant above / right of the grid,
                       extrapolated below / left of it; linear in time, the end records outside.
                     pysphys' older layout (rows time;x;z;vx;vz, one per node and time, clamped at
                     every edge) still loads.
                     MESH-IN (DualSPHysics' mesh data; pysphys/boundaries/inout/meshdata.py), instead of
                     <gridveldata> and alone in <imposevelocity mode="3">:
                       <meshdata file="data.csv">         mesh data, DualSPHysics' CSV layout JMeshTDatas-200817
                           <magnitude v="true"/>           (true) the doc's flag; the file's DataType decides:
                                                           float = a speed along the zone's direction,
                                                           float3 = the velocity's components
                           <reverse v="false"/>            (false) negates the data
                           <initialtime v="0"/>            (0 s) data time = run time + initialtime
                           <setpos x="0" y="0" z="0"/>     (0) moves the mesh
                           <setvelmul x="1" y="1" z="1"/>  (1) scales an array named Vel (not VelDir)
                           <setveladd x="0" y="0" z="0"/>  (0) adds to an array named Vel
                           <timeloop tbegin="1" tend="5"/> loops the data from the row nearest tbegin
                       </meshdata>
                     (or the same as attributes: magnitude, reverse, initialtime, setx/y/z, setmulx/y/z,
                     setaddx/y/z). The file: line 0 Format;DataName;DataUnits;DataType;Data12;Npt1;Npt2;
                     Npt3;PtRef.x;..;Vec1.x;..;Vec3.z;DirDat.x;..; line 1 their values (JMeshTDatas-200817,
                     float or float3, nodes PtRef + c1 Vec1 + c2 Vec2 + c3 Vec3, Data12 = uniform along axis 3);
                     line 2 labels; then time;values rows, c1 fastest. Multilinear in space, clamped to the
                     mesh; linear in time, the end rows held. The binary .mbi4 form is refused (write CSV).
                     A level from mesh data: <imposezsurf mode="1"><meshdata file=...> with initialtime and
                     setpos (2-D, or a single-column mesh: the value at the zone's centre; in 3-D a line of
                     points dp apart across the zone's width, the nearest point's level for each particle,
                     horizontal directions only; timeloop on a level is refused).
                     Not supported by pysphys, refused with its line: <awas> (active wave absorption of a
                     wave-making zone). -->
                <inoutzone>
                    <refilling value="2" />
                    <inputtreatment value="1" />
                    <layers value="6" />
                    <zone2d>
                        <line>
                            <point x="8" z="0" />
                            <point2 x="8" z="2" />
                            <direction x="-1" z="0" />
                        </line>
                    </zone2d>
                    <imposevelocity mode="2" />
                    <imposerhop mode="1" />
                    <imposezsurf mode="2">
                        <savevtk value="false" />
                        <remove value="false" />
                        <zsurf0 value="1.0" units_comment="m" />
                        <zsurfmin value="0.1" units_comment="m" />
                        <zsurffit value="0" units_comment="m" />
                    </imposezsurf>
                </inoutzone>

                <!-- ZONE 12: zsurf replayed from a file (time;zsurf), hydrostatic density -->
                <inoutzone>
                    <refilling value="0" />
                    <inputtreatment value="2" />
                    <layers value="4" />
                    <zone2d>
                        <line>
                            <point x="6" z="0" />
                            <point2 x="6" z="1" />
                        </line>
                    </zone2d>
                    <imposevelocity mode="0">
                        <velocity v="0.5" />
                    </imposevelocity>
                    <imposerhop mode="1" />
                    <imposezsurf mode="1">
                        <zsurffile file="InOut_zsurf.csv" />
                    </imposezsurf>
                </inoutzone>

                <!-- a switched-off zone: skipped entirely, even its (incomplete) content -->
                <inoutzone active="false">
                    <layers value="4" />
                </inoutzone>
            </inout>
        </special>
        <parameters>
            <parameter key="StepAlgorithm" value="2" />
            <parameter key="Kernel" value="2" />
            <parameter key="ViscoTreatment" value="1" />
            <parameter key="Visco" value="0.01" />
            <parameter key="DensityDT" value="2" />
            <parameter key="TimeMax" value="2" units_comment="s" />
            <parameter key="TimeOut" value="0.05" units_comment="s" />
            <simulationdomain>
                <posmin x="default" y="default" z="default" />
                <posmax x="default" y="default" z="default + 50%" />
            </simulationdomain>
        </parameters>
    </execution>
</case>
