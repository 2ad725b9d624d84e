<?xml version="1.0" encoding="UTF-8" ?>
<!--
  pysphys annotated template: <execution><special><accinputs>, accelerations added to chosen particles
  (DualSPHysics' JDsAccInput; pysphys/physics/accinput.py). The usual use: a tank that DualSPHysics should not
  move (no <motion>) while its fluid feels the tank's motion, e.g. a sloshing test on a shaking table.

  <accinput mkfluid="LIST">  or  <accinput mkbound="LIST">
      LIST: mk values such as 0, 1-3 or 0,2-4. mkfluid: those fluid mks; mkbound: floating bodies only
      (a fixed or moving mkbound is refused at the solver's start, as is an mk the case does not have).
      One input per mk. Several <accinput> may be given.
    <time start end>              (0 .. the end of the run) the input acts while start <= t <= end [s]
    <acccentre x y z>             (0,0,0) the centre r is measured from [m]
    <globalgravity value>         (required) 1: the case's gravity still acts on these particles;
                                  0: it is removed from them (give it in the table instead, as linz = -9.81)
    one of
    <acctimes>                    the table in the XML: <timevalue time linx liny linz angx angy angz/>,
                                  a missing value is 0; at least 2 rows, in increasing time
    <acctimesfile value>          the table in a file, relative to the case: one row per time,
                                  time;linx;liny;linz;angx;angy;angz (';' or ',' or spaces; '#' comments and
                                  a header line are skipped); gencase copies it next to Case.xml
    Units: time [s], lin [m/s2], ang [rad/s2]. Between rows the values are linear in time; before the first
    row and after the last one they are the first/last row's.

  What each particle of the mks gets, at the step's start time t (before the time step is chosen):
      a += a_lin + dw/dt x r + w x (w x r) + C ,   r = x - acccentre
      C = 2 (w_y v_z - w_z (v_y - vl_y),  w_z v_x - w_x (v_z - vl_z),  w_x v_y - w_y (v_x - vl_x))
  with a_lin and dw/dt from the table, and w and the frame velocity vl integrated from it row by row (0 at the
  first row, then w_k = w_k-1 + (dw/dt)_k (t_k - t_k-1)), interpolated like the table. All exactly as
  DualSPHysics' JDsAccInput computes them, including where that departs from a rigid rotating frame: the
  w terms only while dw/dt is not zero (none at a constant w), w x (w x r) pointing inwards, and vl taken off
  in one product of each Coriolis component.
  For a floating body each of its particles gets its mass (masspart) times that acceleration, so a body far
  from the fluid accelerates by a_lin exactly.

  The 2018 form is read too (with a notice): <accinput><mkfluid value="0"/> ... <datafile value="f.csv"/>.
  pysphys' Run.out names the inputs (AccInputs).
-->
<case>
    <casedef>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" />
            <rhop0 value="1000" />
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
            <definition dp="0.01" units_comment="m">
                <pointmin x="-0.1" y="0" z="-0.1" />
                <pointmax x="0.7" y="0" z="0.5" />
            </definition>
            <commands>
                <mainlist>
                    <setshapemode>dp | bound</setshapemode>
                    <setdrawmode mode="full" />
                    <!-- a 0.6 m tank, three layers of wall -->
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="-0.03" y="0" z="-0.03" />
                        <size x="0.66" y="0" z="0.43" />
                    </drawbox>
                    <!-- its inside emptied, then 0.12 m of water (mkfluid 0) and 0.12 m of another
                         fluid mk on top of it (mkfluid 1), each driven by its own input below -->
                    <setmkvoid />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="0.6" y="0" z="0.45" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="0.6" y="0" z="0.12" />
                    </drawbox>
                    <setmkfluid mk="1" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0.12" />
                        <size x="0.6" y="0" z="0.12" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
    </casedef>
    <execution>
        <special>
            <accinputs>
                <!-- the shaking table from a file: gravity removed here and given by the table's linz -->
                <accinput mkfluid="0">
                    <acccentre x="0.3" y="0" z="0" comment="metres" />
                    <globalgravity value="0" />
                    <acctimesfile value="AccInput_table.csv" />
                </accinput>
                <!-- the same tank pitching about its bottom centre from 0.5 s to 2 s (table in the XML) -->
                <accinput mkfluid="1">
                    <time start="0.5" end="2.0" />
                    <acccentre x="0.3" y="0" z="0" />
                    <globalgravity value="1" />
                    <acctimes>
                        <timevalue time="0.0" />
                        <timevalue time="0.5" angy="0.4" />
                        <timevalue time="1.5" angy="-0.4" />
                        <timevalue time="2.0" />
                    </acctimes>
                </accinput>
            </accinputs>
        </special>
        <!-- nothing else is needed: the tank itself stands still (no <motion>) -->
        <parameters>
            <parameter key="StepAlgorithm" value="2" />
            <parameter key="Kernel" value="2" />
            <parameter key="ViscoTreatment" value="1" />
            <parameter key="Visco" value="0.05" />
            <parameter key="DensityDT" value="2" />
            <parameter key="DensityDTvalue" value="0.1" />
            <!-- the inputs' tables end at 2 s; after their last row they keep its values -->
            <parameter key="TimeMax" value="2.0" />
            <parameter key="TimeOut" value="0.02" />
        </parameters>
    </execution>
</case>
