<?xml version="1.0" encoding="UTF-8" ?>
<!-- Materials for the DEM template (_FmtXML_Properties.xml): our own values, typical of each material. -->
<materials>
    <property name="steel">
        <Young_Modulus value="2.0e11" comment="Pa" />
        <PoissonRatio value="0.30" />
        <Restitution_Coefficient value="0.80" />
        <Kfric value="0.40" comment="kinetic friction coefficient" />
    </property>
    <property name="wood">
        <Young_Modulus value="1.0e10" comment="Pa" />
        <PoissonRatio value="0.35" />
        <Restitution_Coefficient value="0.50" />
        <Kfric value="0.45" />
    </property>
</materials>
