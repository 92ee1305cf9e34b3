<?xml version="1.0"?>
<ViewModel xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
  <Program xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/view.html">
    <Name xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">program</Name>
    <Activities xmlns="http://schemas.microsoft.com/robotics/authoring/2006/10/model.html">
      <Service>
        <Name>GenericDifferentialDrive</Name>
        <FriendlyName>Generic Differential Drive</FriendlyName>
        <Contract>http://schemas.microsoft.com/robotics/2006/05/drive.html</Contract>
        <Instances><ServiceInstance><Name>GenericDifferentialDrive</Name></ServiceInstance></Instances>
      </Service>
      <Service>
        <Name>GenericContactSensors</Name>
        <FriendlyName>Generic Contact Sensors</FriendlyName>
        <Contract>http://schemas.microsoft.com/2006/06/contactsensor.html</Contract>
        <Instances><ServiceInstance><Name>GenericContactSensors</Name></ServiceInstance></Instances>
      </Service>
      <Activity>
        <Name>activity</Name>
        <IsRoot>true</IsRoot>
        <Actions>
          <Action>
            <Name>Start</Name>
            <IsStartHandler>true</IsStartHandler>
            <Nodes>
              <Calculate><Name>power</Name><Expression>0.5</Expression></Calculate>
            </Nodes>
            <Snippets>
              <Snippet>
                <Name>__use__1</Name>
                <Snippets>
                  <Snippet>
                    <Name>snippet</Name>
                    <Nodes>
                      <NoOp><Name>noop</Name><Markers><Skip /></Markers></NoOp>
                      <Calculate><Name>left</Name><Expression>value</Expression><Markers><Skip /></Markers></Calculate>
                      <Calculate><Name>right</Name><Expression>value</Expression><Markers><Skip /></Markers></Calculate>
                      <Join><Name>join</Name><Markers><Skip /></Markers><Messages><Message><Name>LeftWheelPower</Name></Message><Message><Name>RightWheelPower</Name></Message></Messages></Join>
                      <Invoke>
                        <Name>call</Name>
                        <Peer>program.GenericDifferentialDrive.GenericDifferentialDrive</Peer>
                        <Hint><DssType><Name>Microsoft.Robotics.Services.Drive.Proxy.SetDrivePower</Name><Contract>http://schemas.microsoft.com/robotics/2006/05/drive.html</Contract></DssType></Hint>
                        <ResponseTypeChoice><Name>iftype</Name><Sources>
                          <ResponseSource><Name>out</Name></ResponseSource>
                          <ResponseSource><Name>fault</Name><Hint><DssType><Name>W3C.Soap.Fault</Name></DssType></Hint></ResponseSource>
                        </Sources></ResponseTypeChoice>
                      </Invoke>
                    </Nodes>
                    <Connections>
                      <Connection><From>program.activity.Start.__use__1.snippet.noop.source</From><To>program.activity.Start.__use__1.snippet.left.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__1.snippet.noop.source</From><To>program.activity.Start.__use__1.snippet.right.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__1.snippet.left.source</From><To>program.activity.Start.__use__1.snippet.join.LeftWheelPower.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__1.snippet.right.source</From><To>program.activity.Start.__use__1.snippet.join.RightWheelPower.sink</To></Connection>
                      <Connection><From>program.activity.Start.__use__1.snippet.join.source</From><To>program.activity.Start.__use__1.snippet.call.in</To></Connection>
                    </Connections>
                  </Snippet>
                </Snippets>
              </Snippet>
              <Snippet>
                <Name>__use__2</Name>
                <Subscriptions>
                  <Subscription>
                    <Name>subscribe</Name>
                    <Peer>program.GenericContactSensors.GenericContactSensors</Peer>
                    <Hint><DssType><Name>Microsoft.Robotics.Services.ContactSensor.Proxy.Update</Name><Contract>http://schemas.microsoft.com/2006/06/contactsensor.html</Contract></DssType></Hint>
                  </Subscription>
                </Subscriptions>
              </Snippet>
            </Snippets>
            <Nodes>
              <Choice><Name>pressed</Name><Conditions><Condition><Name>yes</Name><Test>Pressed</Test></Condition></Conditions></Choice>
              <Calculate><Name>stop</Name><Expression>0.0</Expression></Calculate>
            </Nodes>
            <Connections>
              <Connection><From>program.activity.Start.request</From><To>program.activity.Start.power.sink</To></Connection>
              <Connection><From>program.activity.Start.power.source</From><To>program.activity.Start.__use__1.snippet.noop.sink</To></Connection>
              <Connection><From>program.activity.Start.__use__2.subscribe</From><To>program.activity.Start.pressed.sink</To></Connection>
              <Connection><From>program.activity.Start.pressed.yes.source</From><To>program.activity.Start.stop.sink</To></Connection>
              <Connection><From>program.activity.Start.stop.source</From><To>program.activity.Start.__use__1.snippet.noop.sink</To></Connection>
              <Connection><From>program.activity.Start.__use__1.snippet.call.iftype.fault</From><To>program.activity.Start.stop.sink</To></Connection>
            </Connections>
          </Action>
        </Actions>
      </Activity>
    </Activities>
  </Program>
  <ProgramView>
    <Activities>
      <Activity>
        <Actions>
          <Action>
            <Model>program.activity.Start</Model>
            <Boxes>
              <Box><Left>300</Left><Top>80</Top><UseActivity><Model>program.activity.Start.__use__1</Model></UseActivity></Box>
              <Box><Left>60</Left><Top>240</Top><UseActivity><Model>program.activity.Start.__use__2</Model></UseActivity></Box>
            </Boxes>
          </Action>
        </Actions>
      </Activity>
    </Activities>
  </ProgramView>
</ViewModel>
