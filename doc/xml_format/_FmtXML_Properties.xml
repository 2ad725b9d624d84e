<?xml version="1.0" encoding="UTF-8" ?>
<!--
  pysphys annotated template: <casedef><properties>, the materials of the DEM contact of floating bodies
  (<parameter key="RigidAlgorithm" value="2">; DualSPHysics' JCaseProperties and InteractionForcesDEM;
  pysphys/case/properties.py and pysphys/physics/dem.py).

  RigidAlgorithm  0 collision-free (floating bodies feel the fluid only, they pass through walls and each other)
                  1 SPH (default: floating-wall and floating-floating pairs as DBC pairs)
                  2 DEM (those pairs replaced by the DEM contact below); 3 Chrono is refused by pysphys

  <properties>
    <propertyfile file path>   the <property> children of the element at path (here "materials") in another
                               XML file, relative to the case (gencase copies it next to Case.xml)
    <property name="X" ...>    child elements are values with their attributes (<Young_Modulus value=...>);
                               attributes other than name are simple values (Restitution_Coefficient_User=...)
    <links><link mkbound|mkfluid|mk="LIST" property="a + b"/></links>   which mk takes which properties
  A <floating mkbound= property=> links its mkbound too. A value is taken from the first of an mk's properties,
  sorted by name, that has it.

  DEM needs, for every fixed, moving and floating mk (checked at gencase, one line naming the mk otherwise):
    <Young_Modulus value>            E [Pa], finite and > 0
    <PoissonRatio value>             -1 < nu < 1
    <Restitution_Coefficient value>  0 < e <= 1   (Restitution_Coefficient_User="..." replaces it)
    <Kfric value>                    kinetic friction coefficient >= 0 (Kfric_User="..." replaces it)
  The contact (each floating particle against the particles of other blocks closer than dp, spheres of
  diameter dp): Hertz normal force kn d^1.5 with kn = 4/(3 (tau1 + tau2)) sqrt(dp/4), tau = (1 - nu^2)/E,
  damping from the mean restitution, a friction bounded by kfric Fn; see pysphys/physics/dem.py.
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
            <definition dp="0.02" units_comment="m">
                <pointmin x="-0.1" y="0" z="-0.1" />
                <pointmax x="1.1" y="0" z="0.6" />
            </definition>
            <commands>
                <mainlist>
                    <!-- a steel tank (mkbound 0) -->
                    <setmkbound mk="0" />
                    <drawbox>
                        <boxfill>bottom | left | right</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="1" y="0" z="0.5" />
                    </drawbox>
                    <!-- two wooden blocks (mkbound 1 and 2: two floating bodies), one above the other -->
                    <setmkbound mk="1" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.4" y="0" z="0.1" />
                        <size x="0.08" y="0" z="0.08" />
                    </drawbox>
                    <setmknextbound next="true" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.42" y="0" z="0.3" />
                        <size x="0.08" y="0" z="0.08" />
                    </drawbox>
                    <!-- some water at the side -->
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0.8" y="0" z="0.02" />
                        <size x="0.16" y="0" z="0.06" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <floatings>
            <floating mkbound="1-2" relativeweight="0.6" property="wood" />
        </floatings>
        <properties>
            <propertyfile file="Materials_DEM.xml" path="materials" />
            <!-- a softer bounce for the tank than its material's 0.8 -->
            <property name="bouncy_less" Restitution_Coefficient_User="0.6" />
            <links>
                <link mkbound="0" property="steel + bouncy_less" />
            </links>
        </properties>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" />
            <parameter key="Visco" value="0.1" />
            <!-- DEM contact between the blocks and with the tank -->
            <parameter key="RigidAlgorithm" value="2" />
            <parameter key="TimeMax" value="1.0" />
            <parameter key="TimeOut" value="0.05" />
        </parameters>
    </execution>
</case>
