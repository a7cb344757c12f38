<robot name="kr5_sixx"/>
